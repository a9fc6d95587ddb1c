"""The frames an ipympl canvas sends to the browser, encoded in a third of the time.

An ipympl canvas (matplotlib's web-canvas protocol) sends every new frame as a PNG: the whole
canvas the first time, after that only the pixels that changed, on a transparent ground
("diff" mode). matplotlib encodes it with Pillow, whose adaptive row filters and level-6
deflate take 7–10 ms for an 880 × 306 app figure: half the kernel's share of a slider move.
A diff frame is mostly transparent zeros; with no row filter and level-1 deflate the same
frame takes 2–3 ms and is about as large. :func:`install` gives a canvas this encoder; the
protocol (when a frame is full or a diff, what the canvas remembers) is unchanged.
"""

from __future__ import annotations

import functools
import struct
import zlib

import numpy as np

#: The first bytes of every PNG file (PNG specification, section 5.2).
_SIGNATURE = b"\x89PNG\r\n\x1a\n"
#: The state of matplotlib's web canvas (``backend_webagg_core``) that a frame reads and sets.
_PROTOCOL = ("get_diff_image", "_png_is_old", "_last_buff", "_force_full", "set_image_mode", "get_renderer")


def png_rgba(pixels: np.ndarray, level: int = 1) -> bytes:
    """A PNG of an RGBA image: 8 bits a channel, no row filter, deflate at ``level``.

    Parameters
    ----------
    pixels : ndarray of uint8, shape (height, width, 4)
        The image, top row first.
    level : int, optional
        zlib compression level, 0–9 (1: fastest that still shrinks long runs of zeros).
    """
    if isinstance(level, bool) or not isinstance(level, int) or not 0 <= level <= 9:
        raise ValueError(f"level must be a zlib compression level, an integer 0 … 9, got {level!r}")
    pixels = np.asarray(pixels)
    if pixels.dtype != np.uint8 or pixels.ndim != 3 or pixels.shape[2] != 4:
        raise ValueError(f"pixels must be uint8 of shape (height, width, 4), got {pixels.dtype} {pixels.shape}")
    height, width, _ = pixels.shape
    rows = np.zeros((height, 1 + 4 * width), np.uint8)  # each row: filter type 0, then its bytes
    rows[:, 1:] = pixels.reshape(height, 4 * width)
    header = struct.pack(">IIBBBBB", width, height, 8, 6, 0, 0, 0)  # 8-bit RGBA, not interlaced
    return (_SIGNATURE + _chunk(b"IHDR", header) + _chunk(b"IDAT", zlib.compress(rows, level))
            + _chunk(b"IEND", b""))


def _chunk(kind: bytes, data: bytes) -> bytes:
    return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(data, zlib.crc32(kind)))


def frame(canvas) -> bytes | None:
    """The next frame of a web canvas, as its ``get_diff_image`` gives it: None when nothing
    was drawn since the last frame; the whole canvas the first time, after a resize or where a
    pixel is not opaque (a diff cannot show it); otherwise only the changed pixels."""
    if not canvas._png_is_old:
        return None
    pixels = np.asarray(canvas.get_renderer().buffer_rgba())
    current = pixels.view(np.uint32)[..., 0]  # one number a pixel: one comparison a pixel
    if canvas._force_full or current.shape != canvas._last_buff.shape or (pixels[..., 3] != 255).any():
        canvas.set_image_mode("full")
        output = current
    else:
        canvas.set_image_mode("diff")
        output = np.where(current != canvas._last_buff, current, 0)
    canvas._last_buff = current.copy()
    canvas._force_full = False
    canvas._png_is_old = False
    return png_rgba(output.view(np.uint8).reshape(*output.shape, 4))


def install(canvas) -> bool:
    """Give a web canvas (ipympl's) the fast frame encoder; a canvas without matplotlib's web
    protocol (Agg, inline, another version's) is left as it is. Returns whether it was given."""
    if not all(hasattr(canvas, name) for name in _PROTOCOL):
        return False
    canvas.get_diff_image = functools.partial(frame, canvas)
    return True
