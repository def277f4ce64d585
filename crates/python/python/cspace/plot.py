"""Figures of scenes, maps and plans in matplotlib (``pip install "cspace[plot]"``).

Each function draws into a matplotlib ``Axes`` and returns it::

    import matplotlib.pyplot as plt
    import cspace, cspace.plot

    scene = cspace.Scene.seed()
    plan = scene.plan(samples=300)
    fig, (a, b, c) = plt.subplots(1, 3, figsize=(12, 4))
    cspace.plot.workspace(a, scene, q=plan.configs[0], circles=3)
    cspace.plot.cspace(b, scene, path=plan)
    cspace.plot.taskspace(c, scene)
    anim = cspace.plot.animate(scene, plan)        # a FuncAnimation

The colours are the CLI's figures' (``cspace.PALETTE``, from the Rust crate that draws them);
the C-space puts θ1 across and θ2 up, each cell centred on its sample angle
(``Scene.map_extent``), and cuts a path where it crosses the 0/2π seam as the CLI does
(``Scene.split_path``). A ``Scene`` or ``Plan`` shown in a notebook draws itself with these.
"""

from __future__ import annotations

import io
from typing import Any, Optional, Sequence, Tuple, Union

import numpy as np

from ._cspace import PALETTE, Plan, Roadmap, Scene

try:
    from matplotlib import patches
    from matplotlib.collections import LineCollection
    from matplotlib.colors import ListedColormap
except ImportError as e:  # pragma: no cover - the message is the point
    raise ImportError(
        'cspace.plot needs matplotlib: pip install "cspace[plot]" (or pip install matplotlib)'
    ) from e

__all__ = ["color", "workspace", "cspace", "taskspace", "animate", "figure"]


def color(name: str, index: int = 0) -> Tuple[float, float, float]:
    """The palette colour ``name`` as matplotlib RGB floats (``"links"`` takes ``index``)."""
    c = PALETTE[name]
    if name == "links":
        c = c[index % len(c)]
    return (c[0] / 255.0, c[1] / 255.0, c[2] / 255.0)


def _configuration(scene: Scene, q) -> np.ndarray:
    if q is None:
        return np.array(scene.start if scene.start is not None else np.zeros(scene.dof))
    return np.asarray(q, dtype=np.float64)


def _draw_obstacles(ax, scene: Scene, **style) -> None:
    obstacles = scene.obstacles()
    for x, y, r in obstacles["circles"]:
        ax.add_patch(patches.Circle((x, y), r, **style))
    for p in obstacles["polygons"]:
        ax.add_patch(patches.Polygon(p, closed=True, **style))


def _frame(ax, scene: Scene) -> None:
    (x0, y0), (x1, y1) = scene.workspace
    ax.set_xlim(x0, x1)
    ax.set_ylim(y0, y1)
    ax.set_aspect("equal")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")


def workspace(ax, scene: Scene, q=None, circles: Optional[int] = None, trace=None):
    """The arm at ``q`` (default: the query start, or zeros) among the obstacles, inside the
    scene's frame. Links are drawn in the palette's link colours, a link in contact in the
    ``colliding`` red; ``circles=d`` overlays the circle tree's circles at depth ``d`` (those
    touching an obstacle highlighted); ``trace`` (an ``(M, 2)`` array or a ``Plan``) draws the
    end effector's path."""
    q = _configuration(scene, q)
    _draw_obstacles(ax, scene, facecolor=color("obstacle"), edgecolor=color("obstacle_outline"),
                    linewidth=0.8, zorder=1)
    exact = scene.checker("exact")
    touching = {link for link, _ in exact.contacts(q)}
    for first, second in exact.self_contacts(q):
        touching |= {first, second}
    if trace is not None:
        configs = trace.configs if isinstance(trace, Plan) else np.asarray(trace)
        tips = np.array([scene.joint_positions(c)[-1] for c in configs])
        ax.plot(tips[:, 0], tips[:, 1], color=color("path"), linewidth=1.2, zorder=2)
    if circles is not None:
        centres, hits = scene.tree_circles(q, circles)
        for (x, y, r), hit in zip(centres, hits):
            ax.add_patch(patches.Circle((x, y), r, fill=False, linewidth=0.8, zorder=3,
                                        edgecolor=color("tree_hit" if hit else "tree_circle")))
    pts = scene.joint_positions(q)
    for i in range(scene.dof):
        c = color("colliding") if i in touching else color("links", i)
        ax.plot(pts[i:i + 2, 0], pts[i:i + 2, 1], color=c, linewidth=3,
                solid_capstyle="round", zorder=4)
    ax.plot(pts[:-1, 0], pts[:-1, 1], "s", color=color("joint"), markersize=5, zorder=5)
    ax.plot(pts[-1, 0], pts[-1, 1], "o", color=color("end_effector"), markersize=6, zorder=5)
    _frame(ax, scene)
    return ax


def _path_configs(path) -> np.ndarray:
    return path.configs if isinstance(path, Plan) else np.asarray(path, dtype=np.float64)


def cspace(ax, grid_or_scene: Union[Scene, np.ndarray], path=None, roadmap=None,
           scene: Optional[Scene] = None, resolution: int = 256,
           joints: Optional[Sequence[int]] = None, q=None):
    """The C-space map: θa across, θb up (``joints``, default ``(0, 1)``), collision cells in
    the palette's ``collision`` grey on white. Give a scene (the map is computed at
    ``resolution``) or a map from ``Scene.cspace_map`` with ``scene=``. ``path`` (a ``Plan``
    or an ``(M, dof)`` array) is drawn cut at the 0/2π seam with start and goal markers;
    ``roadmap`` (a ``cspace.Roadmap``, or ``(nodes (N, dof), edges (E, 2) node indices)``) is
    drawn under it, its edges cut at the seam too; ``q`` marks a configuration."""
    if isinstance(grid_or_scene, Scene):
        scene = grid_or_scene
        grid = scene.cspace_map(resolution=resolution, joints=joints)
    else:
        grid = np.asarray(grid_or_scene)
        if scene is None:
            raise ValueError("scene: give the scene a map was made from (scene=...)")
        if grid.ndim != 2 or grid.shape[0] != grid.shape[1]:
            raise ValueError(f"grid_or_scene: expected an (N, N) map, got shape {grid.shape}")
    n = grid.shape[0]
    left, right, bottom, top = scene.map_extent(n, joints=joints)
    cmap = ListedColormap([color("collision"), color("background")])
    # vmin/vmax: a fully free (or fully blocked) map keeps its colour.
    ax.imshow(grid.T, origin="lower", extent=(left, right, bottom, top), cmap=cmap,
              vmin=0, vmax=255, interpolation="nearest", zorder=0)
    a, b = (0, 1) if joints is None else tuple(joints)
    if roadmap is not None:
        nodes, edges = (roadmap.nodes, roadmap.edges) if isinstance(roadmap, Roadmap) else roadmap
        nodes = np.asarray(nodes, dtype=np.float64)
        # One collection for every edge: a plot call per edge takes seconds for a few
        # thousand edges.
        pieces = [piece for i, j in np.asarray(edges, dtype=np.int64).reshape(-1, 2)
                  for piece in scene.split_path(nodes[[i, j]], joints=(a, b))]
        ax.add_collection(LineCollection(pieces, colors=[color("roadmap")], linewidths=0.5,
                                         alpha=0.6, zorder=1))
        shown = nodes[:, [a, b]].copy()
        for k, joint in enumerate((a, b)):
            if scene.limits[joint] is None:
                shown[:, k] %= 2 * np.pi
        ax.plot(shown[:, 0], shown[:, 1], ".", color=color("roadmap"), markersize=2, zorder=1)
    if path is not None:
        configs = _path_configs(path)
        for piece in scene.split_path(configs, joints=(a, b)):
            ax.plot(piece[:, 0], piece[:, 1], color=color("path"), linewidth=2, zorder=2)
        ends = [scene.split_path(configs[[k]], joints=(a, b))[0][0] for k in (0, -1)]
        ax.plot(*ends[0], "o", color=color("start"), markersize=7, zorder=3)
        ax.plot(*ends[1], "o", color=color("goal"), markersize=7, zorder=3)
    if q is not None:
        p = scene.split_path(np.asarray(q, dtype=np.float64)[None, :], joints=(a, b))[0][0]
        ax.plot(*p, "o", color=color("configuration"), markersize=6, zorder=4)
    ax.set_xlim(left, right)
    ax.set_ylim(bottom, top)
    ax.set_aspect("equal")
    ax.set_xlabel(f"θ{a + 1} (rad)")
    ax.set_ylabel(f"θ{b + 1} (rad)")
    return ax


def taskspace(ax, scene: Scene, resolution: int = 256, **task_map_args):
    """The task space over the scene's frame: where the end effector can go collision-free
    (``free``), only in collision (``blocked``) or not at all (``unreachable``), with the
    obstacles outlined."""
    grid = scene.task_map(resolution=resolution, **task_map_args)
    (x0, y0), (x1, y1) = scene.workspace
    classes = np.zeros(grid.shape, dtype=np.int64)
    classes[grid == 128] = 1
    classes[grid == 255] = 2
    cmap = ListedColormap([color("unreachable"), color("blocked"), color("free")])
    # Row 0 of the task map is the top of the frame.
    ax.imshow(classes, origin="upper", extent=(x0, x1, y0, y1), cmap=cmap, vmin=0, vmax=2,
              interpolation="nearest", zorder=0)
    _draw_obstacles(ax, scene, fill=False, edgecolor=color("obstacle_outline"), linewidth=1.0,
                    zorder=1)
    _frame(ax, scene)
    return ax


def figure(scene: Scene, plan: Optional[Plan] = None, q=None, resolution: int = 128,
           roadmap: Optional[Roadmap] = None):
    """A figure of two panes, the workspace (at ``q``, else the plan's start) and the C-space
    (with the plan's path and the roadmap): what a notebook shows for a ``Scene``, a ``Plan``
    or a ``Roadmap``."""
    import matplotlib.figure

    fig = matplotlib.figure.Figure(figsize=(8, 4), dpi=72, layout="constrained")
    left, right = fig.subplots(1, 2)
    if q is None and plan is not None:
        q = plan.configs[0]
    workspace(left, scene, q=q, trace=plan)
    if scene.dof >= 2:
        cspace(right, scene, path=plan, roadmap=roadmap, resolution=resolution)
    else:
        right.set_axis_off()
    return fig


def _repr_png(obj: Union[Scene, Plan, Roadmap]) -> bytes:
    """PNG bytes of :func:`figure` for a notebook's ``_repr_png_``."""
    if isinstance(obj, Plan):
        fig = figure(obj.scene, plan=obj)
    elif isinstance(obj, Roadmap):
        fig = figure(obj.scene, roadmap=obj)
    else:
        fig = figure(obj)
    out = io.BytesIO()
    fig.savefig(out, format="png")
    return out.getvalue()


def animate(scene: Scene, plan, fig=None, frames: int = 60, interval: int = 50,
            resolution: int = 128) -> Any:
    """The arm moving along ``plan`` (a ``Plan`` or an ``(M, dof)`` array), workspace beside
    C-space, as a ``matplotlib.animation.FuncAnimation`` of ``frames`` frames spaced evenly by
    joint-space length (``anim.save("plan.gif")``, or ``anim.to_jshtml()`` in a notebook)."""
    from matplotlib.animation import FuncAnimation

    configs = _path_configs(plan)
    along = _resample(scene, configs, frames)
    if fig is None:
        import matplotlib.pyplot as plt

        fig = plt.figure(figsize=(8, 4))
    left, right = fig.subplots(1, 2) if not fig.axes else fig.axes[:2]
    cspace(right, scene, path=plan, resolution=resolution)
    marker, = right.plot([], [], "o", color=color("configuration"), markersize=6, zorder=4)

    def draw(k):
        left.clear()
        workspace(left, scene, q=along[k], trace=along[: k + 1])
        p = scene.split_path(along[k][None, :])[0][0]
        marker.set_data([p[0]], [p[1]])
        return [marker]

    return FuncAnimation(fig, draw, frames=len(along), interval=interval, blit=False)


def _resample(scene: Scene, configs: np.ndarray, frames: int) -> np.ndarray:
    """``frames`` configurations evenly spaced along the path (steps the short way round on
    wrapping joints, straight on limited ones)."""
    if len(configs) < 2 or frames < 2:
        return np.array(configs[:1]) if len(configs) else np.zeros((1, scene.dof))
    wrapping = np.array([lim is None for lim in scene.limits])
    steps = np.diff(configs, axis=0)
    steps[:, wrapping] = (steps[:, wrapping] + np.pi) % (2 * np.pi) - np.pi
    lengths = np.linalg.norm(steps, axis=1)
    total = lengths.sum()
    at = np.concatenate([[0.0], np.cumsum(lengths)])
    out = []
    for s in np.linspace(0.0, total, frames):
        i = min(int(np.searchsorted(at, s, side="right")) - 1, len(steps) - 1)
        t = 0.0 if lengths[i] == 0 else (s - at[i]) / lengths[i]
        out.append(configs[i] + t * steps[i])
    return np.array(out)

