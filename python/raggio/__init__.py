"""raggio for Python: scenes from files, strings or dicts, renders as numpy arrays.

The scene dict is the scene file: ``load_dict(d)`` takes the document a TOML or JSON
scene holds (``docs/scene-format.md``), with the same keys, defaults and messages, and a
mesh object may give its triangles as numpy arrays. ``render`` returns linear float32
(H, W, 3) arrays, bit-identical to the ``raggio`` command's PFM of the same scene and
seed. Loading, rendering and writing are the Rust library's own code.
"""

from __future__ import annotations

import sys
import time
from typing import Any, Callable, Dict, Optional, Sequence, Tuple, Union

import numpy as np

from . import _raggio
from ._raggio import (
    AOVS,
    Scene,
    SceneError,
    load_dict,
    load_file,
    load_string,
    write_image,
)

__all__ = [
    "AOVS",
    "Image",
    "Scene",
    "SceneError",
    "load_dict",
    "load_file",
    "load_string",
    "render",
    "show",
    "write_image",
]

ProgressCallback = Callable[[int, int], Any]


class _TextBar:
    """A progress bar on standard error, for when tqdm is not installed."""

    def __init__(self, stream=None) -> None:
        """A bar on ``stream`` (standard error by default)."""
        self.stream = stream if stream is not None else sys.stderr
        self.start = time.monotonic()
        self.last = ""

    def __call__(self, done: int, total: int) -> None:
        """Redraw the bar at ``done`` of ``total`` tiles (only when it changes)."""
        width = 30
        filled = width * done // max(total, 1)
        line = "\r[{}{}] {}/{} tiles, {:.1f} s".format(
            "#" * filled, "." * (width - filled), done, total, time.monotonic() - self.start
        )
        if line != self.last:
            self.stream.write(line)
            self.stream.flush()
            self.last = line

    def close(self) -> None:
        """End the bar's line."""
        if self.last:
            self.stream.write("\n")
            self.stream.flush()


class _TqdmBar:
    """A tqdm bar over the render's tiles (every pass's, when the number is known)."""

    def __init__(self, tqdm) -> None:
        """A bar from ``tqdm`` (``tqdm.auto``'s, which suits terminals and notebooks)."""
        self.bar = tqdm(total=0, unit="tile", desc="raggio")

    def __call__(self, done: int, total: int) -> None:
        """Move the bar to ``done`` of ``total`` tiles."""
        if self.bar.total != total:
            self.bar.total = total
        self.bar.n = done
        self.bar.refresh()

    def close(self) -> None:
        """Close the bar."""
        self.bar.close()


def _bar():
    """A tqdm bar if tqdm is installed, else a text bar on standard error."""
    try:
        from tqdm.auto import tqdm
    except ImportError:
        return _TextBar()
    return _TqdmBar(tqdm)


def render(
    scene: Scene,
    *,
    spp: Optional[int] = None,
    seed: int = 0,
    threads: int = 0,
    width: Optional[int] = None,
    height: Optional[int] = None,
    progress: Union[bool, ProgressCallback] = False,
    aovs: Optional[Sequence[str]] = None,
    time_limit: Optional[float] = None,
) -> Union[np.ndarray, Tuple[np.ndarray, Dict[str, np.ndarray]]]:
    """Render ``scene`` and return its image as a float32 (H, W, 3) numpy array.

    The array is linear radiance, row 0 at the top, C-contiguous, and bit for bit the
    pixels of ``raggio render SCENE -o OUT.pfm --seed SEED`` (a PFM stores the rows
    bottom-up: ``np.flipud`` of it).

    spp, width, height: override the scene's samples per pixel and resolution, as the
        command's ``--samples``, ``--width`` and ``--height`` do (the view window is
        kept).
    seed: the seed of the random sample patterns.
    threads: worker threads for this render's own pool; 0 uses every core. The image
        is the same for any count.
    progress: True draws a tqdm bar (a text bar on standard error without tqdm); a
        callable is called as ``progress(done, total)`` in tiles, from this thread.
    aovs: names from ``raggio.AOVS`` ("albedo", "normal", "depth", "position", "uv",
        "object_id"); with them the result is ``(image, {name: array})``, each array
        float32 (H, W, C) with C = 1 for depth and object_id and 3 otherwise.
    time_limit: render passes until this many seconds are up (at least one), as
        ``--time-limit`` does; the image is the mean of the passes.

    The GIL is released while rendering, so other Python threads run, and Ctrl-C
    (KeyboardInterrupt) stops the render within a fraction of a second.
    """
    bar = None
    callback: Optional[ProgressCallback] = None
    if progress is True:
        bar = _bar()
        callback = bar
    elif callable(progress):
        callback = progress
    elif progress not in (False, None):
        raise TypeError("progress: expected a bool or a callable (done, total)")
    try:
        return _raggio.render(
            scene,
            spp=spp,
            seed=seed,
            threads=threads,
            width=width,
            height=height,
            progress=callback,
            aovs=list(aovs) if aovs is not None else None,
            time_limit=time_limit,
        )
    finally:
        if bar is not None:
            bar.close()


class Image:
    """A rendered image for notebooks: displayed as the PNG ``write_image`` writes.

    ``data`` is the linear float array; ``png`` the encoded bytes.
    """

    def __init__(self, array: np.ndarray, png: bytes) -> None:
        """An image of ``array`` shown as ``png``."""
        self.data = array
        self.png = png

    def _repr_png_(self) -> bytes:
        """The PNG bytes, which Jupyter displays."""
        return self.png

    def save(self, path: str) -> None:
        """Write the image to ``path`` (.png, .jpg, .pfm, .exr), as ``write_image``."""
        write_image(path, self.data)

    def __repr__(self) -> str:
        """The image's size."""
        h, w = self.data.shape[:2]
        return f"<raggio.Image {w}×{h}>"


def show(
    array: np.ndarray,
    *,
    scene: Optional[Scene] = None,
    exposure: Optional[float] = None,
    tonemap: Optional[str] = None,
) -> Image:
    """Return an ``Image`` of a linear (H, W, 3) array that a notebook displays.

    It is encoded as ``write_image`` encodes a PNG: the scene's exposure, tone mapping
    and sRGB curve (the defaults without ``scene``), with ``exposure`` and ``tonemap``
    overriding them.
    """
    png = _raggio.encode_png(array, scene=scene, exposure=exposure, tonemap=tonemap)
    return Image(np.asarray(array), png)
