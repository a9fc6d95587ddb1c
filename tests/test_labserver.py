"""The course's Jupyter server extension: kernel websockets without Nagle's delay."""

import json
import logging
import types

import pytest

from tblib import labserver
from tblib.__main__ import main

jupyter_server = pytest.importorskip("jupyter_server")
from jupyter_server.extension.config import ExtensionConfigManager  # noqa: E402
from jupyter_server.services.kernels.connection.channels import ZMQChannelsWebsocketConnection  # noqa: E402


class Handler:
    """A stand-in for tornado's websocket handler: records what is set on it."""

    def __init__(self):
        self.nodelay = []

    def set_nodelay(self, value):
        self.nodelay.append(value)


class Connection:
    """A stand-in kernel connection class."""

    def __init__(self, handler):
        self.websocket_handler, self.connected = handler, False

    def connect(self):
        self.connected = True
        return "the base class's future"


def test_a_connection_sets_nodelay_before_it_connects_and_returns_what_its_base_returns():
    handler = Handler()
    connection = labserver.without_nagle(Connection)(handler)
    assert connection.connect() == "the base class's future"
    assert handler.nodelay == [True] and connection.connected
    assert isinstance(connection, Connection)


def test_wrapping_twice_changes_nothing():
    once = labserver.without_nagle(Connection)
    assert labserver.without_nagle(once) is once
    assert labserver.without_nagle(Connection) is once  # one class, however often the server loads


@pytest.mark.parametrize("configured", [None, Connection])
def test_loading_the_extension_wraps_the_configured_connection_class(configured):
    settings = {"kernel_websocket_connection_class": configured}
    server_app = types.SimpleNamespace(web_app=types.SimpleNamespace(settings=settings),
                                       log=logging.getLogger("test"))
    labserver._load_jupyter_server_extension(server_app)
    wrapped = settings["kernel_websocket_connection_class"]
    assert issubclass(wrapped, configured or ZMQChannelsWebsocketConnection)
    assert wrapped.sends_without_nagle


def test_jupyter_server_finds_the_extension_point():
    assert labserver._jupyter_server_extension_points() == [{"module": "tblib.labserver"}]


def test_lab_setup_enables_it_for_the_servers_of_an_environment(tmp_path, capsys):
    assert main(["lab-setup", "--prefix", str(tmp_path)]) == 0
    path = tmp_path / labserver.CONFIG_FILE
    assert str(path) in capsys.readouterr().out
    assert json.loads(path.read_text()) == {"ServerApp": {"jpserver_extensions": {"tblib.labserver": True}}}
    # read as a Jupyter server reads its environment's configuration
    manager = ExtensionConfigManager(read_config_path=[str(tmp_path / "etc" / "jupyter")])
    assert manager.get_jpserver_extensions() == {"tblib.labserver": True}
    assert main(["lab-setup", "--prefix", str(tmp_path)]) == 0  # again: the same file


def test_lab_setup_refuses_a_prefix_that_is_not_a_folder(tmp_path, capsys):
    with pytest.raises(SystemExit) as stop:
        main(["lab-setup", "--prefix", str(tmp_path / "missing")])
    assert stop.value.code == 2
    assert "--prefix: prefix must be the folder of a Python environment" in capsys.readouterr().err
