"""Type stubs of the cspace package (the native module cspace._cspace, re-exported)."""

import os
from typing import Any, Callable, Dict, List, Literal, Optional, Sequence, Tuple, Union

import numpy as np
import numpy.typing as npt

__version__: str
DEFAULT_DEPTH: int
"""The circle tree's default depth (study numbering: depth 1 is the root circle alone)."""
BACKENDS: List[str]
"""The collision back ends: ``["tree", "exact", "parry"]``."""
PALETTE: Dict[str, Any]
"""The CLI figures' colours, ``{name: (r, g, b)}`` bytes; ``"links"`` is a list of them."""
PLAN_DEFAULTS: Dict[str, Any]
"""``Scene.plan``'s defaults (``cspace plan``'s): samples, k, seed, edges, resolution (of
discrete edges), smoothing, grid_resolution."""

Backend = Literal["tree", "exact", "parry"]
PlannerName = Literal["prm", "prm-star", "lazy-prm", "rrt-connect", "grid"]
RoadmapPlannerName = Literal["prm", "prm-star", "lazy-prm"]
EdgeModeName = Literal["certified", "discrete"]
Convention = Literal["relative", "absolute"]

_Config = Union[Sequence[float], npt.NDArray[np.floating[Any]], npt.NDArray[np.integer[Any]]]
_Configs = Union[Sequence[Sequence[float]], npt.NDArray[Any]]
_Point = Union[Sequence[float], npt.NDArray[Any]]
_Int = Union[int, np.integer[Any]]
_Float = Union[float, int, np.floating[Any], np.integer[Any]]

class SceneError(ValueError):
    """A scene file or text was refused; the message is the CLI's ``file: field: rule``."""

class PlanError(ValueError):
    """Planning failed: no path, a start or goal in collision, an unreachable goal point, the
    time limit ran out."""

class Scene:
    """A planar arm among obstacles, a plotting frame and an optional query."""

    def __init__(
        self,
        links: Sequence[float],
        base: _Point,
        circles: Optional[_Configs] = None,
        polygons: Optional[Sequence[_Configs]] = None,
        link_radius: Optional[float] = None,
        convention: Convention = "relative",
        limits: Optional[Sequence[Optional[Tuple[float, float]]]] = None,
        self_collision: bool = False,
        workspace: Optional[Tuple[_Point, _Point]] = None,
        start: Optional[_Config] = None,
        goal: Optional[_Config] = None,
        goal_point: Optional[_Point] = None,
        name: str = "scene",
    ) -> None: ...
    def with_obstacles(
        self, circles: Optional[_Configs] = None, polygons: Optional[Sequence[_Configs]] = None
    ) -> Scene: ...
    def without_obstacles(self) -> Scene: ...
    def with_query(
        self,
        start: Optional[_Config] = None,
        goal: Optional[_Config] = None,
        goal_point: Optional[_Point] = None,
    ) -> Scene: ...
    def obstacles(self) -> Dict[str, Any]: ...
    def map_extent(
        self, resolution: Optional[_Int] = None, joints: Optional[Sequence[int]] = None
    ) -> Tuple[float, float, float, float]: ...
    def split_path(
        self, configs: _Configs, joints: Optional[Sequence[int]] = None
    ) -> List[npt.NDArray[np.float64]]: ...
    def tree_circles(
        self, q: _Config, depth: _Int
    ) -> Tuple[npt.NDArray[np.float64], npt.NDArray[np.bool_]]: ...
    def _repr_png_(self) -> Optional[bytes]: ...
    def _repr_html_(self) -> str: ...

    @staticmethod
    def load(path: Union[str, os.PathLike[str]]) -> Scene: ...
    @staticmethod
    def seed() -> Scene: ...
    @staticmethod
    def from_toml(text: str, origin: str = "<string>") -> Scene: ...
    @staticmethod
    def from_json(text: str, origin: str = "<string>") -> Scene: ...
    def with_points(self, points: npt.ArrayLike, radius: float) -> Scene:
        """A new scene with one more obstacle: an (N, 2) array of points, each a disc of
        ``radius`` metres (0 allowed), as a laser scan or a point cloud gives them."""
    @property
    def name(self) -> str: ...
    @property
    def origin(self) -> str: ...
    @property
    def dof(self) -> int: ...
    @property
    def links(self) -> npt.NDArray[np.float64]: ...
    @property
    def base(self) -> Tuple[float, float]: ...
    @property
    def convention(self) -> Convention: ...
    @property
    def limits(self) -> List[Optional[Tuple[float, float]]]: ...
    @property
    def obstacle_count(self) -> int: ...
    @property
    def self_collision(self) -> bool: ...
    @property
    def workspace(self) -> Tuple[Tuple[float, float], Tuple[float, float]]: ...
    @property
    def start(self) -> Optional[npt.NDArray[np.float64]]: ...
    @property
    def goal(self) -> Optional[npt.NDArray[np.float64]]: ...
    @property
    def goal_point(self) -> Optional[Tuple[float, float]]: ...
    @property
    def fingerprint(self) -> str: ...
    def to_toml(self) -> str: ...
    def sample(self, n: int, seed: int = 1) -> npt.NDArray[np.float64]: ...
    def joint_positions(self, q: Union[_Config, _Configs]) -> npt.NDArray[np.float64]: ...
    def checker(self, backend: Backend = "exact", depth: Optional[int] = None) -> Checker: ...
    def cspace_map(
        self,
        resolution: int = 512,
        backend: Backend = "exact",
        depth: Optional[int] = None,
        joints: Optional[Sequence[int]] = None,
        at: Optional[_Config] = None,
    ) -> npt.NDArray[np.uint8]: ...
    def plan(
        self,
        planner: PlannerName = "prm",
        samples: Optional[_Int] = None,
        k: Optional[_Int] = None,
        seed: Optional[_Int] = None,
        edges: Optional[EdgeModeName] = None,
        resolution: Optional[_Float] = None,
        max_draws: Optional[_Int] = None,
        smoothing: Optional[_Int] = None,
        grid_resolution: Optional[_Int] = None,
        range: Optional[_Float] = None,
        time_limit: Optional[_Float] = None,
        start: Optional[_Config] = None,
        goal: Optional[_Config] = None,
        goal_point: Optional[_Point] = None,
        validity: Optional[Callable[[npt.NDArray[np.float64]], Any]] = None,
        vectorized: bool = False,
        threads: Optional[_Int] = None,
    ) -> Plan: ...
    def task_map(
        self,
        resolution: int = 512,
        backend: Backend = "exact",
        depth: Optional[int] = None,
        samples: Optional[int] = None,
        seed: int = 0,
    ) -> npt.NDArray[np.uint8]: ...

class Checker:
    """A collision checker over a scene, from ``Scene.checker``."""

    @property
    def backend(self) -> Backend: ...
    @property
    def depth(self) -> Optional[int]: ...
    @property
    def dof(self) -> int: ...
    @property
    def verdicts(self) -> str: ...
    @property
    def clearances(self) -> str: ...
    def collides(self, q: _Config) -> bool: ...
    def collides_many(self, Q: _Configs) -> npt.NDArray[np.bool_]: ...
    def contacts(self, q: _Config) -> List[Tuple[int, int]]: ...
    def self_contacts(self, q: _Config) -> List[Tuple[int, int]]: ...
    def clearance(self, q: _Config) -> Optional[float]: ...
    def clearance_many(self, Q: _Configs) -> npt.NDArray[np.float64]: ...
    def motion_valid(
        self,
        a: _Config,
        b: _Config,
        edges: EdgeModeName = "certified",
        resolution: Optional[_Float] = None,
    ) -> bool: ...

class Plan:
    """A planned path, from ``Scene.plan``: the content of ``cspace plan``'s ``path.json``."""

    @property
    def planner(self) -> PlannerName: ...
    @property
    def scene(self) -> Optional[Scene]: ...
    @staticmethod
    def from_json(text: str, scene: Optional[Scene] = None) -> Plan: ...
    def _repr_png_(self) -> Optional[bytes]: ...
    def _repr_html_(self) -> str: ...
    @property
    def angles(self) -> str: ...
    @property
    def configs(self) -> npt.NDArray[np.float64]: ...
    @property
    def length(self) -> float: ...
    @property
    def length_before_smoothing(self) -> float: ...
    @property
    def stats(self) -> Dict[str, Any]: ...
    def to_dict(self) -> Dict[str, Any]: ...
    def to_json(self) -> str: ...
    def __len__(self) -> int: ...
    def trajectory(
        self,
        max_velocity: Optional[Union[float, Sequence[float]]] = None,
        max_acceleration: Optional[Union[float, Sequence[float]]] = None,
        dt: float = 0.01,
        blend: float = 0.1,
    ) -> Trajectory: ...

class Roadmap:
    """A roadmap built once and queried many times (``cspace plan --save-roadmap`` /
    ``--roadmap``); ``nodes`` and ``edges`` are its graph for plotting."""

    def __init__(
        self,
        scene: Scene,
        planner: RoadmapPlannerName = "prm",
        samples: Optional[_Int] = None,
        k: Optional[_Int] = None,
        seed: Optional[_Int] = None,
        edges: Optional[EdgeModeName] = None,
        resolution: Optional[_Float] = None,
        max_draws: Optional[_Int] = None,
        time_limit: Optional[_Float] = None,
        threads: Optional[_Int] = None,
    ) -> None: ...
    def query(
        self,
        start: Optional[_Config] = None,
        goal: Optional[_Config] = None,
        goal_point: Optional[_Point] = None,
        smoothing: Optional[_Int] = None,
        seed: Optional[_Int] = None,
        time_limit: Optional[_Float] = None,
    ) -> Plan: ...
    @property
    def nodes(self) -> npt.NDArray[np.float64]:
        """``(N, dof)``: the nodes' configurations (wrapping angles in ``[0, 2π)``)."""
    @property
    def edges(self) -> npt.NDArray[np.int64]:
        """``(E, 2)``: each edge's two node indices."""
    @property
    def components(self) -> npt.NDArray[np.int64]: ...
    @property
    def node_count(self) -> int: ...
    @property
    def edge_count(self) -> int: ...
    @property
    def component_count(self) -> int: ...
    @property
    def stats(self) -> Dict[str, Any]: ...
    @property
    def planner(self) -> RoadmapPlannerName: ...
    @property
    def edge_mode(self) -> EdgeModeName: ...
    @property
    def threads(self) -> Optional[int]: ...
    @property
    def scene(self) -> Scene: ...
    def to_json(self) -> str: ...
    @staticmethod
    def from_json(text: str, scene: Scene, threads: Optional[_Int] = None) -> Roadmap: ...
    def _repr_png_(self) -> Optional[bytes]: ...
    def _repr_html_(self) -> str: ...
    def __len__(self) -> int: ...

class Trajectory:
    """The time-optimal motion along a plan's path, from ``Plan.trajectory``: the rows of
    ``cspace plan --trajectory``'s ``trajectory.csv``."""

    @property
    def t(self) -> npt.NDArray[np.float64]: ...
    @property
    def q(self) -> npt.NDArray[np.float64]: ...
    @property
    def v(self) -> npt.NDArray[np.float64]: ...
    @property
    def a(self) -> npt.NDArray[np.float64]: ...
    @property
    def duration(self) -> float: ...
    @property
    def dt(self) -> float: ...
    @property
    def certified(self) -> bool: ...
    @property
    def blends(self) -> int: ...
    @property
    def stops(self) -> int: ...
    @property
    def max_velocity(self) -> List[float]: ...
    @property
    def max_acceleration(self) -> List[float]: ...
    @property
    def blend(self) -> float: ...
    def __len__(self) -> int: ...
