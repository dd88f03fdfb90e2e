"""Type stubs of posegeo's compiled module (re-exported by the posegeo package)."""

import os
from typing import Callable, NamedTuple, Optional, Sequence, Union, overload

import numpy as np
from numpy.typing import ArrayLike, NDArray

__version__: str

PathLike = Union[str, os.PathLike]
FloatArray = NDArray[np.float64]
IntArray = NDArray[np.int64]

#: Names of the measures, in the order of conventions.md:
#: ['angle', 'position', 'spheres', 'geodesic-approx', 'geodesic'].
metrics: list[str]

class FormatError(Exception):
    """Bad input data; ``str(e)`` is ``"FILE:LINE: message"`` as the CLI prints it."""

    message: str
    file: str
    line: int
    def __init__(self, message: str, file: str = "", line: int = 0) -> None: ...

class Skeleton:
    """An ASF kinematic skeleton (read-only). Joint 0 is the root, joint b+1 the end of bone b."""

    @property
    def name(self) -> str: ...
    @property
    def source(self) -> str: ...
    @property
    def length_unit(self) -> float: ...
    @property
    def joints(self) -> int: ...
    @property
    def bones(self) -> int: ...
    @property
    def dofs(self) -> int: ...
    @property
    def names(self) -> list[str]:
        """Joint names: 'root', then the bone names."""
    @property
    def points(self) -> int:
        """Points of F: each distinct place once (ASF: = joints)."""
    @property
    def point_names(self) -> list[str]:
        """Per point of F: the name of the first joint at that place."""
    @property
    def point_joints(self) -> IntArray:
        """Per point of F: its joint index."""
    @property
    def bone_names(self) -> list[str]: ...
    @property
    def parents(self) -> IntArray:
        """Parent joint of every joint, -1 for the root."""
    @property
    def bone_parents(self) -> IntArray: ...
    @property
    def dof_names(self) -> list[str]:
        """'bone.rx' etc., one per entry of θ."""
    @property
    def dof_bones(self) -> IntArray: ...
    @property
    def lengths(self) -> FloatArray:
        """(bones,) in the ASF length unit."""
    @property
    def directions(self) -> FloatArray:
        """(bones, 3) rest directions, as written in the file."""
    @property
    def lower_limits(self) -> FloatArray:
        """(dofs,) radians, -inf where none."""
    @property
    def upper_limits(self) -> FloatArray:
        """(dofs,) radians, +inf where none."""
    def find_bone(self, name: str) -> int: ...
    def same_topology(self, other: Skeleton) -> tuple[bool, str]: ...
    def fk(self, theta: ArrayLike, root: Optional[ArrayLike] = None) -> FloatArray:
        """F(θ): (dofs,) -> (points, 3); (frames, dofs) -> (frames, points, 3)."""
    def jacobian(self, theta: ArrayLike) -> FloatArray:
        """∂F/∂θ: (3·points, dofs)."""
    def metric_tensor(self, theta: ArrayLike) -> FloatArray:
        """G = JᵀJ: (dofs, dofs)."""
    def metric_trace(self, theta: ArrayLike) -> float: ...
    def bone_directions(self, theta: ArrayLike) -> FloatArray:
        """(bones, 3) world directions R_b·d_b."""

class Motion:
    """Joint angles of every frame (radians); theta and root are views of its memory."""

    def __init__(
        self, theta: ArrayLike, root: Optional[ArrayLike] = None, fps: float = 120.0, source: str = ""
    ) -> None: ...
    @property
    def theta(self) -> FloatArray:
        """(frames, dofs) radians, a view."""
    @property
    def root(self) -> FloatArray:
        """(frames, 6): TX TY TZ RX RY RZ, a view."""
    fps: float
    source: str
    @property
    def frames(self) -> int: ...
    @property
    def dofs(self) -> int: ...
    @property
    def frame_numbers(self) -> IntArray: ...
    def __len__(self) -> int: ...

class BvhMotion:
    """A BVH file: its joints (End Sites included) and channel values."""

    @property
    def source(self) -> str: ...
    @property
    def names(self) -> list[str]: ...
    @property
    def parents(self) -> IntArray: ...
    @property
    def offsets(self) -> FloatArray:
        """(joints, 3)."""
    @property
    def end_sites(self) -> NDArray[np.bool_]: ...
    @property
    def channels(self) -> list[list[str]]: ...
    @property
    def channel_offsets(self) -> IntArray: ...
    @property
    def values(self) -> FloatArray:
        """(frames, channels) as in the file, a view."""
    @property
    def frame_time(self) -> float: ...
    @property
    def fps(self) -> float: ...
    @property
    def frames(self) -> int: ...
    @property
    def joints(self) -> int: ...
    @property
    def rotation_dofs(self) -> int: ...
    def positions(self, frame: Optional[int] = None) -> FloatArray:
        """(joints, 3) for one frame, (frames, joints, 3) for all."""
    def __len__(self) -> int: ...

class MdsResult(NamedTuple):
    coordinates: FloatArray
    eigenvalues: FloatArray
    first_component_share: float

class BandwidthSearch(NamedTuple):
    bandwidth: float
    labels: IntArray
    modes: IntArray
    clusters: int
    steps: int

class MannWhitneyResult(NamedTuple):
    u: float
    z: float
    p: float
    exact: bool

# ---- files -----------------------------------------------------------------
def load_asf(path: PathLike) -> Skeleton: ...
def parse_asf(text: str, name: str = "<string>") -> Skeleton: ...
def load_amc(path: PathLike, skeleton: Skeleton, fps: float = 120.0) -> Motion: ...
def parse_amc(text: str, skeleton: Skeleton, name: str = "<string>", fps: float = 120.0) -> Motion: ...
def retarget(motion: Motion, source_skeleton: Skeleton, target_skeleton: Skeleton) -> Motion: ...
def load_bvh(path: PathLike) -> BvhMotion: ...

class PoseSet:
    """Selected frames of several motion files on one reference model (see :func:`load`)."""

    @property
    def skeleton(self) -> Skeleton: ...
    @property
    def theta(self) -> NDArray[np.float64]: ...
    @property
    def root(self) -> NDArray[np.float64]: ...
    @property
    def files(self) -> list[str]: ...
    @property
    def trials(self) -> list[str]: ...
    @property
    def fps(self) -> list[float]: ...
    @property
    def motion(self) -> NDArray[np.int64]: ...
    @property
    def frame(self) -> NDArray[np.int64]: ...
    @property
    def time(self) -> NDArray[np.float64]: ...
    def labels_tsv(self, path: Optional[PathLike] = None) -> str: ...
    def __len__(self) -> int: ...

def load(
    files: Sequence[PathLike],
    reference: Optional[PathLike] = None,
    frames: Union[None, str, Sequence[int]] = None,
    fps: Optional[float] = None,
    stride: Optional[int] = None,
    source_fps: Optional[float] = None,
    threads: int = 0,
    position_tolerance: float = 1e-9,
    position_channels: Optional[str] = None,
) -> PoseSet: ...
def load_rows(
    path: PathLike,
    reference: Optional[PathLike] = None,
    source_fps: Optional[float] = None,
    threads: int = 0,
    position_tolerance: float = 1e-9,
    position_channels: Optional[str] = None,
) -> PoseSet: ...
def load_model(path: PathLike, position_tolerance: float = 1e-9, position_channels: Optional[str] = None) -> Skeleton: ...
def load_motion(
    path: PathLike,
    reference: Optional[PathLike] = None,
    source_fps: Optional[float] = None,
    position_tolerance: float = 1e-9,
    position_channels: Optional[str] = None,
) -> Motion: ...
def parse_bvh(text: str, name: str = "<string>") -> BvhMotion: ...
def to_bvh(skeleton: Skeleton, motion: Motion) -> BvhMotion: ...
@overload
def write_amc(path: PathLike, skeleton: Skeleton, motion: Motion) -> None: ...
@overload
def write_amc(path: PathLike, skeleton: Skeleton, theta: ArrayLike) -> None: ...
@overload
def write_bvh(path: PathLike, skeleton: Skeleton, motion: Motion) -> None: ...
@overload
def write_bvh(path: PathLike, skeleton: Skeleton, theta: ArrayLike) -> None: ...
@overload
def write_bvh(path: PathLike, bvh: BvhMotion) -> None: ...
def write_npy(path: PathLike, array: ArrayLike) -> None: ...
def read_npy(path: PathLike) -> FloatArray: ...
def find_data_dir(explicit_dir: Optional[PathLike] = None) -> str: ...
def read_manifest(data_dir: PathLike) -> list[dict[str, Union[str, int, float]]]: ...

# ---- measures ----------------------------------------------------------------
def distance(
    skeleton: Skeleton,
    a: ArrayLike,
    b: ArrayLike,
    metric: str = "geodesic-approx",
    segments: int = 10,
    limits: bool = False,
    regularization: float = 1e-07,
    max_seconds: float = 0.0,
    report: bool = False,
) -> Union[float, tuple[float, dict[str, Union[float, int, bool, str]]]]: ...
def distances(
    skeleton: Skeleton,
    a: ArrayLike,
    b: ArrayLike,
    metrics: str = "all",
    segments: int = 10,
    limits: bool = False,
    regularization: float = 1e-07,
    max_seconds: float = 0.0,
) -> dict[str, float]: ...
def geodesic(
    skeleton: Skeleton,
    a: ArrayLike,
    b: ArrayLike,
    segments: int = 10,
    limits: bool = False,
    line: bool = False,
    max_iterations: int = 500,
    solver: str = "block-tridiagonal",
    max_seconds: float = 0.0,
    regularization: float = 1e-07,
) -> tuple[FloatArray, dict[str, Union[float, int, bool, str]]]:
    """(curve (segments+1, dofs), report with length, line_length, ratio, energy, iterations,
    converged, seconds, status, regularization_weight, ...). solver: 'block-tridiagonal', 'ceres' or
    'gradient-descent'."""
def straight_line(a: ArrayLike, b: ArrayLike, segments: int = 10) -> FloatArray: ...
def curve_length(skeleton: Skeleton, curve: ArrayLike) -> float: ...
def curve_energy(skeleton: Skeleton, curve: ArrayLike) -> float: ...
def knn(
    skeleton: Skeleton,
    database: ArrayLike,
    queries: Optional[ArrayLike] = None,
    k: int = 10,
    metric: str = "geodesic-approx",
    segments: int = 10,
    limits: bool = False,
    regularization: float = 1e-07,
    max_seconds: float = 0.0,
    groups: Optional[ArrayLike] = None,
    frames: Optional[ArrayLike] = None,
    query_groups: Optional[ArrayLike] = None,
    query_frames: Optional[ArrayLike] = None,
    window: int = -1,
    threads: int = 0,
    progress: Optional[Callable[[int, int], object]] = None,
    stats: bool = False,
) -> tuple: ...
# Defined in posegeo/__init__.py (pure Python over knn); returns scipy.sparse.csr_matrix.
def knn_graph(
    skeleton: Skeleton,
    thetas: ArrayLike,
    k: int = 10,
    metric: str = "geodesic-approx",
    mode: str = "distance",
    **options: object,
) -> object: ...
def pairwise(
    skeleton: Skeleton,
    thetas: ArrayLike,
    metric: str = "geodesic-approx",
    segments: int = 10,
    limits: bool = False,
    regularization: float = 1e-07,
    max_seconds: float = 0.0,
    threads: int = 0,
    progress: Optional[Callable[[int, int], object]] = None,
) -> FloatArray: ...
def cross(
    skeleton: Skeleton,
    a: ArrayLike,
    b: ArrayLike,
    metric: str = "geodesic-approx",
    segments: int = 10,
    limits: bool = False,
    regularization: float = 1e-07,
    max_seconds: float = 0.0,
    threads: int = 0,
    progress: Optional[Callable[[int, int], object]] = None,
) -> FloatArray: ...

# ---- learning and statistics ---------------------------------------------------
def classical_mds(D: ArrayLike, dims: int = 2) -> MdsResult: ...
def first_component_share(D: ArrayLike) -> float: ...
def nearest_neighbours(D: ArrayLike, queries: Sequence[int], references: Sequence[int]) -> IntArray: ...
@overload
def medoid_shift(D: ArrayLike, bandwidth: float) -> IntArray: ...
@overload
def medoid_shift(D: ArrayLike, bandwidth: float, return_modes: bool) -> Union[IntArray, tuple[IntArray, IntArray]]: ...
def bandwidth_for_clusters(D: ArrayLike, k: int, max_steps: int = 60) -> Optional[BandwidthSearch]: ...
def silhouette_score(D: ArrayLike, labels: Sequence[int]) -> float: ...
def cluster_accuracy(clusters: Sequence[int], classes: Sequence[int]) -> float: ...
def mann_whitney_u(x: Sequence[float], y: Sequence[float]) -> MannWhitneyResult: ...

# ---- the browser viewer (posegeo view) ---------------------------------------------
def view(
    scene: str,
    out: PathLike,
    skeleton: Skeleton,
    motions: Sequence[Motion] = ...,
    *,
    labels: Optional[Sequence[str]] = None,
    a: Optional[ArrayLike] = None,
    b: Optional[ArrayLike] = None,
    segments: int = 10,
    limits: bool = False,
    regularization: float = 1e-07,
    max_seconds: float = 0.0,
    metric: str = "geodesic-approx",
    stride: int = 0,
    knn: Optional[PathLike] = None,
    queries: Optional[ArrayLike] = None,
    pose_only: bool = False,
    title: str = "",
) -> str: ...
