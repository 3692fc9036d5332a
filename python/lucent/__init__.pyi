# Type stubs for the lucent package (the extension module lucent._lucent).
from os import PathLike
from typing import Any, Callable, Literal, Optional, Sequence, Union, overload

import numpy as np
import numpy.typing as npt

__version__: str

Progress = Optional[Callable[[str, float], None]]
Vec3 = Union[str, Sequence[float], npt.ArrayLike]
Path = Union[str, "PathLike[str]"]

class LucentWarning(UserWarning): ...

class PointCloud:
    def __init__(
        self,
        xyz: npt.ArrayLike,
        rgb: Optional[npt.ArrayLike] = None,
        normals: Optional[npt.ArrayLike] = None,
        origin: Optional[Sequence[float]] = None,
        crs: Union[None, str, dict[str, Any]] = None,
        **attributes: npt.ArrayLike,
    ) -> None: ...
    def __len__(self) -> int: ...
    @property
    def origin(self) -> npt.NDArray[np.float64]: ...
    @property
    def xyz(self) -> npt.NDArray[np.float64]: ...
    @property
    def normals(self) -> Optional[npt.NDArray[np.float32]]: ...
    @property
    def x(self) -> npt.NDArray[np.float32]: ...
    @property
    def y(self) -> npt.NDArray[np.float32]: ...
    @property
    def z(self) -> npt.NDArray[np.float32]: ...
    @property
    def rgba(self) -> Optional[npt.NDArray[np.uint8]]: ...
    @property
    def attributes(self) -> dict[str, npt.NDArray[Any]]: ...
    @property
    def crs(self) -> Optional[dict[str, Any]]: ...
    @property
    def memory_bytes(self) -> int: ...

Clouds = Union[PointCloud, Sequence[PointCloud]]

class Prepared:
    def render(
        self,
        *,
        progress: Progress = None,
        width: int = ...,
        height: int = ...,
        size: Union[str, Sequence[int]] = ...,
        repeat: int = ...,
        bg: Vec3 = ...,
        kd: float = ...,
        ka: float = ...,
        light: Vec3 = ...,
        light_space: Literal["view", "world"] = ...,
        eye: Vec3 = ...,
        look_at: Vec3 = ...,
        up: Vec3 = ...,
        fov: float = ...,
        ortho: bool = ...,
        ortho_height: Optional[float] = ...,
        scale: str = ...,
        dpi: Optional[float] = ...,
        m_per_px: Optional[float] = ...,
        view_from: Literal["top", "bottom", "front", "back", "left", "right"] = ...,
        cross_section: Optional[float] = ...,
        opacity: Union[None, float, Sequence[float], str] = ...,
        opacity_by: str = ...,
        natural_density: bool = ...,
        point_size: Union[None, float, str] = ...,
        shading: bool = ...,
        color: Literal["rgb", "intensity", "height", "class", "uniform"] = ...,
        clip_box: Union[str, Sequence[float], Sequence[Union[str, Sequence[float]]]] = ...,
        clip_slab: Union[str, Sequence[str]] = ...,
        section: Union[str, Sequence[str]] = ...,
        clip_invert: bool = ...,
        edges: bool = ...,
        edge_strength: float = ...,
        edge_threshold: float = ...,
        edge_color: Vec3 = ...,
        seed: int = ...,
        bg_image: Path = ...,
        bg_fit: Literal["cover", "contain", "stretch"] = ...,
        bg_dim: float = ...,
        threads: int = ...,
    ) -> npt.NDArray[np.float32]: ...
    @property
    def report(self) -> dict[str, Any]: ...
    def __len__(self) -> int: ...

def read(path: Path, *, progress: Progress = None) -> PointCloud: ...
def write(path: Path, cloud: PointCloud, *, binary: bool = True, progress: Progress = None) -> None: ...
@overload
def normals(
    cloud: PointCloud, *, radius: Optional[float] = None, knn: Optional[int] = None, max_nn: Optional[int] = None,
    curvature: Literal[False] = False, threads: int = 0, seed: Optional[int] = None, progress: Progress = None,
) -> npt.NDArray[np.float32]: ...
@overload
def normals(
    cloud: PointCloud, *, radius: Optional[float] = None, knn: Optional[int] = None, max_nn: Optional[int] = None,
    curvature: Literal[True], threads: int = 0, seed: Optional[int] = None, progress: Progress = None,
) -> tuple[npt.NDArray[np.float32], npt.NDArray[np.float32]]: ...
def planes(
    clouds: Clouds, *, up: Optional[Sequence[float]] = None, threads: int = 0, progress: Progress = None
) -> dict[str, Any]: ...
def render(
    clouds: Clouds,
    *,
    progress: Progress = None,
    width: int = 1024,
    height: int = 1024,
    size: Union[str, Sequence[int]] = "1024x1024",
    repeat: int = 100,
    bg: Vec3 = "black",
    kd: float = 0.7,
    ka: float = 0.3,
    light: Vec3 = "front",
    light_space: Literal["view", "world"] = "view",
    eye: Vec3 = ...,
    look_at: Vec3 = ...,
    up: Vec3 = ...,
    fov: float = 45,
    ortho: bool = False,
    ortho_height: Optional[float] = None,
    scale: str = ...,
    dpi: Optional[float] = None,
    m_per_px: Optional[float] = None,
    view_from: Literal["top", "bottom", "front", "back", "left", "right"] = ...,
    scale_bar: bool = False,
    cross_section: Optional[float] = None,
    opacity: Union[None, float, Sequence[float], str] = 0.25,
    opacity_by: str = ...,
    natural_density: bool = False,
    point_size: Union[None, float, str] = "auto",
    shading: bool = True,
    color: Literal["rgb", "intensity", "height", "class", "uniform"] = ...,
    seed: int = 1,
    bg_image: Path = ...,
    bg_fit: Literal["cover", "contain", "stretch"] = "cover",
    bg_dim: float = 0,
    threads: int = 0,
) -> npt.NDArray[np.float32]: ...
def prepare(clouds: Clouds, *, progress: Progress = None, **options: Any) -> Prepared: ...
def save_png(path: Path, image: npt.ArrayLike, *, progress: Progress = None) -> None: ...
