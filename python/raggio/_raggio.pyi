"""Type stubs of the extension module (crates/raggio-py)."""

import pathlib
from os import PathLike
from typing import Any, Callable, Dict, List, Mapping, Optional, Sequence, Tuple, Union

import numpy as np

_Path = Union[str, "PathLike[str]"]

AOVS: List[str]

class SceneError(ValueError):
    """A scene that cannot be loaded; the message is `raggio check`'s without `error: `."""

    key: Optional[str]
    file: Optional[str]
    line: Optional[int]
    column: Optional[int]

class Scene:
    """A loaded, validated scene."""

    @property
    def width(self) -> int: ...
    @property
    def height(self) -> int: ...
    @property
    def film_size(self) -> Tuple[int, int]: ...
    @property
    def samples(self) -> int: ...
    @property
    def aovs(self) -> List[str]: ...
    @property
    def warnings(self) -> List[str]: ...
    @property
    def inputs(self) -> List[pathlib.Path]: ...
    @property
    def name(self) -> str: ...
    def summary(self) -> str: ...
    def _repr_html_(self) -> str: ...

def load_file(
    path: _Path, *, max_texels: Optional[int] = None, max_triangles: Optional[int] = None
) -> Scene: ...
def load_string(
    text: str,
    format: str = "toml",
    *,
    name: str = "<string>",
    directory: Optional[_Path] = None,
    max_texels: Optional[int] = None,
    max_triangles: Optional[int] = None,
) -> Scene: ...
def load_dict(
    d: Mapping[str, Any],
    *,
    directory: Optional[_Path] = None,
    max_texels: Optional[int] = None,
    max_triangles: Optional[int] = None,
) -> Scene: ...
def render(
    scene: Scene,
    *,
    spp: Optional[int] = None,
    seed: int = 0,
    threads: int = 0,
    width: Optional[int] = None,
    height: Optional[int] = None,
    progress: Optional[Callable[[int, int], Any]] = None,
    aovs: Optional[Sequence[str]] = None,
    time_limit: Optional[float] = None,
) -> Union[np.ndarray, Tuple[np.ndarray, Dict[str, np.ndarray]]]: ...
def write_image(
    path: _Path,
    array: np.ndarray,
    *,
    scene: Optional[Scene] = None,
    exposure: Optional[float] = None,
    tonemap: Optional[str] = None,
) -> None: ...
def encode_png(
    array: np.ndarray,
    *,
    scene: Optional[Scene] = None,
    exposure: Optional[float] = None,
    tonemap: Optional[str] = None,
) -> bytes: ...
