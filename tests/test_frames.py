"""The fast frame encoder of the apps' web canvases: the same pictures as matplotlib's own."""

import io

import matplotlib
import numpy as np
import pytest
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.backends.backend_webagg_core import FigureCanvasWebAggCore, FigureManagerWebAgg
from matplotlib.figure import Figure
from PIL import Image

from tblib import _frames


def decoded(png: bytes) -> np.ndarray:
    with Image.open(io.BytesIO(png)) as image:
        assert image.mode == "RGBA"
        return np.asarray(image)


@pytest.mark.parametrize("shape", [(1, 1), (3, 5), (306, 880)])
@pytest.mark.parametrize("level", [0, 1, 9])
def test_a_png_decodes_to_the_same_pixels(shape, level):
    pixels = np.random.default_rng(7).integers(0, 256, (*shape, 4), dtype=np.uint8)
    pixels[: shape[0] // 2] = 0  # long runs of transparent zeros, as in a diff frame
    assert np.array_equal(decoded(_frames.png_rgba(pixels, level)), pixels)


@pytest.mark.parametrize("pixels", [np.zeros((4, 4, 3), np.uint8), np.zeros((4, 4, 4), np.float64),
                                    np.zeros((16, 4), np.uint8)])
def test_anything_but_rgba_bytes_is_refused(pixels):
    with pytest.raises(ValueError, match=r"pixels must be uint8 of shape \(height, width, 4\)"):
        _frames.png_rgba(pixels)


@pytest.mark.parametrize("level", [-1, 10, 1.5, 1.0, True, "1"])
def test_a_level_that_is_not_zlibs_is_refused(level):
    with pytest.raises(ValueError, match=r"level must be a zlib compression level, an integer 0 … 9"):
        _frames.png_rgba(np.zeros((2, 2, 4), np.uint8), level)


def twin_canvases():
    """Two web canvases with the same figure: one with matplotlib's encoder, one with ours."""
    canvases = []
    for _ in range(2):
        figure = Figure(figsize=(4, 2.5), dpi=100)
        ax = figure.subplots()
        ax.plot([0, 1, 2], [0, 1, 0], gid="line")
        canvas = FigureCanvasWebAggCore(figure)
        FigureManagerWebAgg(canvas, 1)  # no browser: nothing is sent, frames are asked for here
        canvases.append(canvas)
    stock, fast = canvases
    assert _frames.install(fast) and not _frames.install(FigureCanvasAgg(Figure()))
    return stock, fast


def test_every_frame_is_the_picture_matplotlib_sends_in_the_same_mode():
    stock, fast = twin_canvases()
    for step in range(4):
        for canvas in (stock, fast):
            line, = canvas.figure.axes[0].get_lines()
            line.set_ydata([0, 1 + 0.2 * step, 0])
            if step == 2:
                canvas.figure.set_size_inches(4.5, 2.5)  # a new size: a full frame
            canvas.draw()
        expected, ours = stock.get_diff_image(), fast.get_diff_image()
        assert fast._current_image_mode == stock._current_image_mode == ("diff" if step in (1, 3) else "full")
        assert np.array_equal(decoded(ours), decoded(expected)), step
        assert fast.get_diff_image() is None and stock.get_diff_image() is None  # nothing new drawn
    # a diff carries only the changed pixels: the rest is transparent
    assert 0 < (decoded(ours)[..., 3] > 0).mean() < 0.1


def test_a_canvas_that_is_not_opaque_gets_full_frames():
    stock, fast = twin_canvases()
    for canvas in (stock, fast):
        canvas.draw()
        canvas.get_diff_image()
        canvas.figure.patch.set_alpha(0.5)
        canvas.draw()
    assert np.array_equal(decoded(fast.get_diff_image()), decoded(stock.get_diff_image()))
    assert fast._current_image_mode == "full"


@pytest.fixture
def ipympl():
    """ipympl's backend module; importing it makes it pyplot's backend, which is undone after."""
    backend = matplotlib.get_backend()
    yield pytest.importorskip("ipympl.backend_nbagg")
    matplotlib.use(backend)


def test_the_apps_ipympl_canvas_gets_the_encoder(ipympl, monkeypatch):
    canvas = ipympl.Canvas(Figure())
    assert _frames.install(canvas)
    encoded = []
    monkeypatch.setattr(_frames, "png_rgba", lambda pixels: encoded.append(pixels) or b"frame")
    FigureCanvasAgg.draw(canvas)  # the pixels; ipympl's own draw would send them to a browser
    canvas._png_is_old = True
    assert canvas.get_diff_image() == b"frame" and encoded[0].shape == (480, 640, 4)
