"""The native module; use the wrappers of `trigrasp` (they convert the arguments)."""

from typing import Any, Dict, List, Optional, Tuple

import numpy as np
import numpy.typing as npt

from . import Polygon as Polygon, Scenario as Scenario

__version__: str
TRIAL_COLUMNS: List[str]

def verdicts(points: npt.NDArray[np.float64], normals: npt.NDArray[np.float64], half_angle: npt.NDArray[np.float64], method: str = ...) -> Any: ...
def measures(points: npt.NDArray[np.float64], normals: npt.NDArray[np.float64], half_angle: npt.NDArray[np.float64], reference: Optional[npt.NDArray[np.float64]], torque_scale: npt.NDArray[np.float64], force_limit: Optional[float] = ..., force_model: str = ...) -> Dict[str, Any]: ...
def random_grasps(polygon: Polygon, n: int, seed: int = ..., start: int = ...) -> Tuple[npt.NDArray[np.float64], npt.NDArray[np.float64]]: ...
def validate(scenario: Scenario, grasps: Optional[int] = ..., wrenches: int = ..., seed: Optional[int] = ..., band: float = ..., slide: float = ..., sim: Optional[Dict[str, Any]] = ...) -> Dict[str, Any]: ...
def arrays_scenario(polygon: Polygon, points: npt.NDArray[np.float64], half_angle: float) -> Scenario: ...
