"""Type stubs of trigrasp: see the module docstring for the array conventions."""

import os
from typing import Any, Dict, List, Literal, Optional, Tuple, Union, overload

import numpy as np
import numpy.typing as npt

__version__: str
#: Verdict codes: 1 force closure, 0 marginal, -1 none.
FORCE_CLOSURE: int
MARGINAL: int
NONE: int
#: The columns of validate's per-trial table (trials.csv's).
TRIAL_COLUMNS: List[str]

ArrayLike = npt.ArrayLike
Verdicts = npt.NDArray[np.int8]
Floats = npt.NDArray[np.float64]

class Polygon:
    """A simple polygon, validated as a scenario's [object] vertices."""

    def __init__(self, vertices: ArrayLike) -> None:
        """From vertices of shape (M, 2), 3 <= M <= 10000 (ValueError naming `vertices`)."""
    @staticmethod
    def trapezoid() -> Polygon:
        """The trapezoid of Li, Jin & Liu (2003): sides 3, 3, 3, 6."""
    @property
    def vertices(self) -> Floats:
        """Shape (M, 2), counter-clockwise."""
    @property
    def perimeter(self) -> float: ...
    @property
    def area(self) -> float: ...
    @property
    def centroid(self) -> Tuple[float, float]: ...
    @property
    def is_convex(self) -> bool: ...
    def normals_at(self, points: ArrayLike) -> Floats:
        """Inward unit normals at boundary points of shape (N, 3, 2) or (M, 2)."""
    def __len__(self) -> int: ...

class Scenario:
    """A TOML scenario file, validated by the CLI's loader."""

    @staticmethod
    def load(path: Union[str, os.PathLike[str]]) -> Scenario:
        """ValueError naming the file and key; OSError if it cannot be read."""
    @property
    def name(self) -> str: ...
    @property
    def description(self) -> Optional[str]: ...
    @property
    def polygon(self) -> Polygon: ...
    @property
    def half_angle(self) -> float:
        """Friction half-angle, degrees."""
    @property
    def mu(self) -> float: ...
    @property
    def sampling_grasps(self) -> int: ...
    @property
    def seed(self) -> int: ...
    @property
    def grasp_ids(self) -> List[str]: ...
    @property
    def points(self) -> Floats:
        """Contact points of the explicit [[grasps]], shape (K, 3, 2)."""
    @property
    def normals(self) -> Floats:
        """Their inward unit normals, shape (K, 3, 2)."""
    @property
    def torque_reference(self) -> Tuple[float, float]: ...
    @property
    def torque_scale(self) -> float: ...

@overload
def verdicts(
    points: ArrayLike,
    normals: ArrayLike,
    half_angle: ArrayLike,
    method: Literal["wrench", "paper"] = ...,
) -> Verdicts:
    """int8 verdicts of shape (N,) of grasps (N, 3, 2); half-angle in degrees."""
@overload
def verdicts(
    points: ArrayLike, normals: ArrayLike, half_angle: ArrayLike, method: Literal["both"]
) -> Tuple[Verdicts, Verdicts]:
    """(paper, wrench) int8 verdicts."""
def measures(
    points: ArrayLike,
    normals: ArrayLike,
    half_angle: ArrayLike,
    ref: Optional[ArrayLike] = None,
    torque_scale: ArrayLike = 1.0,
    force_limit: Optional[float] = None,
    force_model: Literal["per_finger", "total_normal"] = "per_finger",
) -> Dict[str, npt.NDArray[Any]]:
    """paper, wrench (int8), wrench_margin, measure_deg, epsilon, epsilon_linf,
    critical_half_angle_deg (float64, shape (N,)); with force_limit, capacity (N,) and
    capacity_direction (N, 3)."""
def random_grasps(
    polygon: Union[Polygon, Scenario], n: int, seed: int = 1, start: int = 0
) -> Tuple[Floats, Floats]:
    """(points, normals) of shape (n, 3, 2): grasps start..start+n-1 of `trigrasp sample`."""
def validate(
    scenario_or_arrays: Union[Scenario, str, os.PathLike[str], Tuple[Polygon, ArrayLike, float]],
    wrenches: int = 16,
    seed: Optional[int] = None,
    *,
    grasps: Optional[int] = None,
    band: float = 0.1,
    slide: float = 0.003,
    as_frame: Optional[bool] = None,
    **sim: float,
) -> Any:
    """trials.csv as a dict of arrays, or a pandas DataFrame when pandas is installed."""
