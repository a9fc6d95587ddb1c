"""A Jupyter server extension of the course: kernel messages reach the browser at once.

JupyterLab's server relays every kernel message to the browser over one websocket, and tornado
leaves Nagle's algorithm on for it: a small message written while the previous one is not yet
acknowledged waits for that acknowledgement, and the browser's TCP stack delays it by up to
40 ms (delayed ACK; RFC 1122, section 4.2.3.2, and RFC 896). A slider move of an app sends a
few small messages in a row (the kernel's status, the slider's echo, the new frame, the
readout). After a quiet second the browser acknowledges at once and nothing waits; but right
after other kernel traffic (the browser has just sent and received, and delays its
acknowledgements) the frame waits: notebook 08's speed slider then answers in 69 ms instead of
48 ms (medians of 5 presses, ``tests/test_browser.py``, which prints both cases).

The extension sets ``TCP_NODELAY`` on every kernel websocket, which tornado's documentation
recommends for such traffic (``WebSocketHandler.set_nodelay``). It changes nothing else, and it
works with any kernel connection class the server is configured with.

``python -m tblib lab-setup`` (README command 1) enables it for every Jupyter server of the
environment, with the file a packaged server extension would install
(``etc/jupyter/jupyter_server_config.d/``; an editable install, as the course's, installs no
such files). ``jupyter server extension list`` then shows it; ``jupyter server extension
disable --sys-prefix tblib.labserver`` turns it off.
"""

from __future__ import annotations

import functools
import json
import os
import pathlib
import sys

#: The configuration file :func:`enable` writes, relative to the environment's prefix.
CONFIG_FILE = pathlib.Path("etc", "jupyter", "jupyter_server_config.d", "tblib-trainbridge.json")


def enable(prefix: str | os.PathLike = sys.prefix) -> pathlib.Path:
    """Enable the extension for the Jupyter servers of the environment at ``prefix`` (default:
    this Python's); returns the file written. Running it again changes nothing."""
    prefix = pathlib.Path(prefix)
    if not prefix.is_dir():
        raise ValueError(f"prefix must be the folder of a Python environment, got {str(prefix)!r}")
    path = prefix / CONFIG_FILE
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(json.dumps({"ServerApp": {"jpserver_extensions": {__name__: True}}}, indent=2) + "\n",
                    encoding="utf-8")
    return path


def _jupyter_server_extension_points() -> list[dict]:
    """The entry point Jupyter servers look for (``jpserver_extensions``)."""
    return [{"module": "tblib.labserver"}]


def _load_jupyter_server_extension(server_app) -> None:
    """Wrap the server's kernel websocket connection class in :func:`without_nagle`."""
    from jupyter_server.services.kernels.connection.channels import ZMQChannelsWebsocketConnection

    settings = server_app.web_app.settings
    base = settings.get("kernel_websocket_connection_class") or ZMQChannelsWebsocketConnection
    settings["kernel_websocket_connection_class"] = without_nagle(base)
    server_app.log.info("tblib.labserver: kernel websockets send without Nagle's delay (TCP_NODELAY)")


@functools.cache
def without_nagle(base: type) -> type:
    """A subclass of the kernel websocket connection class ``base`` whose websocket sends each
    message at once (``TCP_NODELAY``) from the moment it connects."""
    if getattr(base, "sends_without_nagle", False):
        return base

    class Connection(base):
        sends_without_nagle = True

        def connect(self):
            self.websocket_handler.set_nodelay(True)
            return super().connect()

    Connection.__name__ = Connection.__qualname__ = f"{base.__name__}WithoutNagle"
    Connection.__doc__ = f"{base.__doc__ or base.__name__}\n\nSends without Nagle's delay (tblib.labserver)."
    return Connection
