"""cspace.plot: the figures' pixels at known points are the CLI palette's colours, the
C-space cells are centred on their sample angles, paths are cut at the seam."""

import math

import numpy as np
import pytest

matplotlib = pytest.importorskip("matplotlib")
matplotlib.use("Agg")

import matplotlib.figure  # noqa: E402

import cspace  # noqa: E402
import cspace.plot  # noqa: E402

TAU = 2 * math.pi


def rgb(name, index=0):
    c = cspace.PALETTE[name]
    return np.array(c[index] if name == "links" else c)


def canvas(size=(5, 5), dpi=100):
    from matplotlib.backends.backend_agg import FigureCanvasAgg

    fig = matplotlib.figure.Figure(figsize=size, dpi=dpi)
    FigureCanvasAgg(fig)
    return fig, fig.subplots()


def pixel(fig, ax, x, y):
    """The RGB of the pixel at data point (x, y)."""
    fig.canvas.draw()
    image = np.asarray(fig.canvas.buffer_rgba())[:, :, :3].astype(int)
    px, py = ax.transData.transform((x, y))
    return image[image.shape[0] - 1 - int(round(py - 0.5)), int(round(px - 0.5))]


def close(a, b, tol=3):
    return np.all(np.abs(np.asarray(a) - np.asarray(b)) <= tol)


def test_the_palette_is_the_clis():
    assert cspace.PALETTE["collision"] == (96, 108, 128)
    assert cspace.PALETTE["background"] == (255, 255, 255)
    assert len(cspace.PALETTE["links"]) == 8
    assert cspace.plot.color("path") == tuple(c / 255 for c in cspace.PALETTE["path"])


def test_cspace_cells_are_centred_on_their_samples():
    scene = cspace.Scene.seed()
    n = 64
    grid = scene.cspace_map(resolution=n)
    step = TAU / n
    assert scene.map_extent(n) == pytest.approx((-step / 2, TAU - step / 2, -step / 2, TAU - step / 2))
    fig, ax = canvas()
    cspace.plot.cspace(ax, scene, resolution=n)
    # A collision cell whose left neighbour is free: 0.4 of a step left of its sample angle
    # is still that cell (a map drawn over [0, 2π] would show the free neighbour there).
    rows, cols = np.nonzero((grid[1:-1, 2:-2] == 0) & (grid[:-2, 2:-2] == 255))
    i, j = rows[0] + 1, cols[0] + 2
    assert close(pixel(fig, ax, (i - 0.4) * step, j * step), rgb("collision"))
    assert close(pixel(fig, ax, (i - 0.6) * step, j * step), rgb("background"))
    # θ1 across, θ2 up: the start (π/2, π/2) is free, (0, 0) collides.
    assert close(pixel(fig, ax, 0.0, 0.0), rgb("collision"))


def test_a_free_map_is_white_and_a_given_map_draws_the_same():
    scene = cspace.Scene.seed().without_obstacles()
    fig, ax = canvas()
    cspace.plot.cspace(ax, scene, resolution=32)
    for x, y in [(0.5, 0.5), (3.0, 1.0), (6.0, 6.0)]:
        assert close(pixel(fig, ax, x, y), rgb("background"))
    seed = cspace.Scene.seed()
    fig2, ax2 = canvas()
    cspace.plot.cspace(ax2, seed.cspace_map(resolution=32), scene=seed)
    assert close(pixel(fig2, ax2, 0.0, 0.0), rgb("collision"))
    with pytest.raises(ValueError, match="scene"):
        cspace.plot.cspace(ax2, seed.cspace_map(resolution=32))


def test_limited_joints_span_their_limits():
    from conftest import ROOT

    scene = cspace.Scene.load(ROOT / "scenes" / "limits.toml")
    (lo0, hi0), (lo1, hi1) = scene.limits
    n = 33
    left, right, bottom, top = scene.map_extent(n)
    s0, s1 = (hi0 - lo0) / (n - 1), (hi1 - lo1) / (n - 1)
    assert (left, right, bottom, top) == pytest.approx((lo0 - s0 / 2, hi0 + s0 / 2, lo1 - s1 / 2, hi1 + s1 / 2))


def test_paths_are_cut_at_the_seam():
    scene = cspace.Scene.seed()
    configs = np.array([[TAU - 0.2, 1.0], [0.2, 1.2], [0.4, 1.4]])
    pieces = scene.split_path(configs)
    assert len(pieces) == 2
    assert pieces[0][-1][0] == pytest.approx(TAU) and pieces[1][0][0] == pytest.approx(0.0)
    # Unwrapped angles (a continuous path) are cut where their wrapped value jumps.
    unwrapped = np.array([[-0.2, 1.0], [0.2, 1.2], [TAU + 0.4, 1.4]])
    assert sum(len(p) for p in scene.split_path(unwrapped)) >= 4
    plan = scene.plan(samples=300)
    fig, ax = canvas()
    cspace.plot.cspace(ax, scene, path=plan, resolution=64)
    for line in ax.lines:
        x, y = line.get_data()
        assert np.all((np.asarray(x) >= -1e-9) & (np.asarray(x) <= TAU + 1e-9))
    start = plan.configs[0]
    assert close(pixel(fig, ax, start[0], start[1]), rgb("start"), tol=10)


def test_workspace_colours():
    scene = cspace.Scene.seed()
    fig, ax = canvas()
    q = np.array([math.pi / 2, math.pi / 2])  # straight up: the free start
    cspace.plot.workspace(ax, scene, q=q)
    pts = scene.joint_positions(q)
    mid0 = (pts[0] + pts[1]) / 2
    mid1 = (pts[1] + pts[2]) / 2
    assert close(pixel(fig, ax, *mid0), rgb("links", 0))
    assert close(pixel(fig, ax, *mid1), rgb("links", 1))
    cx, cy, _ = scene.obstacles()["circles"][0]
    assert close(pixel(fig, ax, cx, cy), rgb("obstacle"))
    # In contact (the arm's default pose (0, 0) crosses obstacle 2): that link is red.
    fig, ax = canvas()
    cspace.plot.workspace(ax, scene, q=[0.0, 0.0], circles=3)
    link, _ = scene.checker().contacts([0.0, 0.0])[0]
    pts = scene.joint_positions([0.0, 0.0])
    a = pts[link] + 0.3 * (pts[link + 1] - pts[link])
    assert close(pixel(fig, ax, *a), rgb("colliding"), tol=30)


def test_taskspace_classes():
    scene = cspace.Scene.seed()
    fig, ax = canvas()
    cspace.plot.taskspace(ax, scene, resolution=64)
    assert close(pixel(fig, ax, 0.03, 0.03), rgb("unreachable"))  # 0.66 m from the base
    assert close(pixel(fig, ax, 0.5, 0.85), rgb("free"))
    classes = scene.task_map(resolution=64)
    rows, cols = np.nonzero(classes[2:-2, 2:-2] == 128)
    r, c = rows[len(rows) // 2] + 2, cols[len(cols) // 2] + 2
    x, y = (c + 0.5) / 64, 1 - (r + 0.5) / 64
    assert close(pixel(fig, ax, x, y), rgb("blocked"))


def test_animation_and_notebook_pictures():
    from matplotlib.animation import FuncAnimation

    scene = cspace.Scene.seed()
    plan = scene.plan(samples=200)
    fig = matplotlib.figure.Figure(figsize=(8, 4))
    anim = cspace.plot.animate(scene, plan, fig=fig, frames=8)
    assert isinstance(anim, FuncAnimation)
    for k in (0, 7):
        anim._func(k)
    left = fig.axes[0]
    end = scene.joint_positions(plan.configs[-1])[-1]
    dots = [l for l in left.lines if l.get_marker() == "o"]
    np.testing.assert_allclose(np.ravel(dots[-1].get_data()), end, atol=1e-9)
    for obj in (scene, plan):
        png = obj._repr_png_()
        assert png[:8] == b"\x89PNG\r\n\x1a\n" and len(png) > 5000
    assert cspace.Plan.from_json(plan.to_json())._repr_png_() is None


def test_a_roadmap_draws_its_edges_cut_at_the_seam():
    """`roadmap=` takes a cspace.Roadmap (or its (nodes, edges) arrays): one line collection
    of its edges in the palette's roadmap colour, an edge across the seam cut into two pieces
    inside [0, 2π], and a dot per node."""
    from matplotlib.collections import LineCollection

    scene = cspace.Scene.seed().without_obstacles()
    roadmap = cspace.Roadmap(scene, samples=60, k=4, seed=2)
    fig, ax = canvas()
    cspace.plot.cspace(ax, scene, roadmap=roadmap, resolution=32)
    (lines,) = [c for c in ax.collections if isinstance(c, LineCollection)]
    segments = lines.get_segments()
    nodes, edges = roadmap.nodes, roadmap.edges
    steps = np.abs(nodes[edges[:, 0]] - nodes[edges[:, 1]])
    across = int(np.sum(np.any(steps > math.pi, axis=1)))
    assert across > 0 and len(segments) >= len(edges) + across
    for s in segments:
        assert np.all((s >= -1e-9) & (s <= TAU + 1e-9))
    assert close(np.asarray(lines.get_colors()[0][:3]) * 255, rgb("roadmap"), tol=1)
    # The node dots: one per node, in the roadmap colour.
    (dots,) = [l for l in ax.lines if l.get_marker() == "."]
    assert len(dots.get_xdata()) == len(nodes)
    # A node's pixel is the roadmap colour over white (its alpha is 1 for the dots).
    x, y = nodes[0]
    assert close(pixel(fig, ax, x, y), rgb("roadmap"), tol=40)
    # The arrays draw the same.
    fig2, ax2 = canvas()
    cspace.plot.cspace(ax2, scene, roadmap=(nodes, edges), resolution=32)
    (lines2,) = [c for c in ax2.collections if isinstance(c, LineCollection)]
    assert len(lines2.get_segments()) == len(segments)
    # A notebook shows a roadmap as the scene's panes with the roadmap: its PNG differs from
    # the scene's alone.
    png = roadmap._repr_png_()
    assert png[:8] == b"\x89PNG\r\n\x1a\n" and png != scene._repr_png_()


def test_a_notebook_shows_the_picture_above_a_table_of_facts():
    """`_repr_html_` (which Jupyter prefers to the PNG) inlines `_repr_png_`'s picture and
    tables what the object is; a plan without its scene still gets its table."""
    import base64
    import re

    scene = cspace.Scene.seed()
    plan = scene.plan(samples=200, seed=3)
    roadmap = cspace.Roadmap(scene, samples=60, k=4, seed=2)
    for obj, facts in (
        (scene, ["seed", "2 links", "absolute", "3</td>"]),
        (plan, ["prm", f"{len(plan)} waypoints", f"{plan.length:.4f} rad"]),
        (roadmap, [f"{roadmap.node_count} nodes", f"{roadmap.edge_count} edges"]),
    ):
        page = obj._repr_html_()
        data = re.search(r'src="data:image/png;base64,([^"]+)"', page)
        assert data is not None, page[:200]
        assert base64.b64decode(data.group(1)) == obj._repr_png_()
        for fact in facts:
            assert fact in page, (fact, page[-600:])
    bare = cspace.Plan.from_json(plan.to_json())._repr_html_()
    assert "<img" not in bare and f"{plan.length:.4f} rad" in bare
