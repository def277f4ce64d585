"""Plans from the module equal `cspace plan`'s path.json for the same seed and options."""

import json
import shutil

import numpy as np
import pytest

import cspace

from conftest import ROOT, SCENES, run_cli

# The first link cannot turn from north to south: discs stand east and west of the base.
WALLED = """
name = "walled"
[arm]
base = [0.5, 0.5]
links = [0.25, 0.25]
angles = "absolute"
[workspace]
min = [0.0, 0.0]
max = [1.0, 1.0]
[[obstacles]]
circle = { center = [0.65, 0.5], radius = 0.05 }
[[obstacles]]
circle = { center = [0.35, 0.5], radius = 0.05 }
[query]
start = [1.5707963267948966, 1.5707963267948966]
goal = [4.71238898038469, 4.71238898038469]
"""

COUNTS = ["samples", "nodes", "edges", "components", "collision_checks"]


def cli_plan(cli, tmp_path, scene_path, *flags):
    out = tmp_path / "plan"
    proc = run_cli(cli, "plan", scene_path, "--frames", "2", "--grid-resolution", "64",
                   "--out", out, *flags, check=False)
    if proc.returncode != 0:
        return None, proc
    return json.loads((out / "path.json").read_text()), proc


def assert_same_plan(plan, want):
    assert plan.planner == want["planner"]
    assert plan.angles == want["angles"]
    np.testing.assert_array_equal(plan.configs, np.array(want["configs"]))
    assert plan.length == want["length"]
    assert plan.length_before_smoothing == want["length_before_smoothing"]
    stats = plan.stats
    for key in COUNTS:
        assert stats[key] == want["stats"][key], key
    assert set(stats) == set(want["stats"])
    d = plan.to_dict()
    assert set(d) == set(want)
    assert d["configs"] == want["configs"]


@pytest.mark.parametrize("path", SCENES, ids=lambda p: p.name)
def test_plan_equals_path_json(cli, tmp_path, path):
    scene = cspace.Scene.load(path)
    want, proc = cli_plan(cli, tmp_path, path, "--samples", "300", "--seed", "5")
    if want is None:
        # The CLI found no path (exit 1): the module must fail the same way.
        assert proc.returncode == 1, proc.stderr
        with pytest.raises(cspace.PlanError):
            scene.plan(samples=300, seed=5)
        return
    plan = scene.plan(samples=300, seed=5)
    assert_same_plan(plan, want)
    assert len(plan) == len(want["configs"]) >= 2
    # The ends are the query's, up to whole turns of wrapping joints.
    turns = lambda a, b: np.abs(np.angle(np.exp(1j * (np.asarray(a) - np.asarray(b)))))
    assert turns(plan.configs[0], scene.start).max() < 1e-12
    if scene.goal is not None:
        assert turns(plan.configs[-1], scene.goal).max() < 1e-12
    chk = scene.checker("exact")
    assert not chk.collides_many(plan.configs).any()


def goal_point_scene(tmp_path, path):
    """The scene at `path` with its goal configuration replaced by the end-effector point it
    reaches: an end-effector goal scene."""
    scene = cspace.Scene.load(path)
    tip = scene.joint_positions(scene.goal)[-1]
    reach = scene.links.sum()
    if np.hypot(*(tip - scene.base)) > 0.9 * reach:
        # A stretched-out goal is singular for numerical IK: take the tip of the first free
        # sampled configuration well inside the reach instead.
        chk = scene.checker("exact")
        Q = scene.sample(500, seed=1)
        tips = np.array([scene.joint_positions(q)[-1] for q in Q])
        inside = np.hypot(*(tips - scene.base).T) < 0.7 * reach
        tip = tips[np.flatnonzero(inside & ~chk.collides_many(Q))[0]]
    lines = [l for l in scene.to_toml().splitlines() if not l.startswith("goal")]
    lines.insert(lines.index("[query]") + 1, f"goal_point = [{float(tip[0])!r}, {float(tip[1])!r}]")
    out = tmp_path / f"point-{path.stem}.toml"
    for other in path.parent.iterdir():  # the files a scene refers to (occupancy maps)
        if other.suffix not in (".toml", ".json", ".md") and other.is_file():
            shutil.copy(other, tmp_path / other.name)
    out.write_text("\n".join(lines) + "\n")
    return out, (float(tip[0]), float(tip[1]))


def assert_plan_or_same_failure(cli, tmp_path, path, kwargs, flags):
    """`scene.plan(**kwargs)` equals `cspace plan path flags`'s path.json, or both fail."""
    scene = cspace.Scene.load(path)
    want, proc = cli_plan(cli, tmp_path, path, *flags)
    if want is None:
        assert proc.returncode == 1, proc.stderr
        with pytest.raises(cspace.PlanError):
            scene.plan(**kwargs)
        return None
    plan = scene.plan(**kwargs)
    assert_same_plan(plan, want)
    assert not scene.checker("exact").collides_many(plan.configs).any()
    return plan


@pytest.mark.parametrize("path", SCENES, ids=lambda p: p.name)
def test_goal_point_plans_equal_path_json(cli, tmp_path, path):
    point_path, tip = goal_point_scene(tmp_path, path)
    scene = cspace.Scene.load(point_path)
    assert scene.goal is None and scene.goal_point == tip
    plan = assert_plan_or_same_failure(
        cli, tmp_path, point_path, dict(samples=300, seed=3), ["--samples", "300", "--seed", "3"]
    )
    if plan is not None:
        end = scene.joint_positions(plan.configs[-1])[-1]
        assert np.hypot(end[0] - tip[0], end[1] - tip[1]) < 1e-5


@pytest.mark.parametrize("path", SCENES, ids=lambda p: p.name)
@pytest.mark.parametrize("goal", ["config", "point"])
def test_rrt_connect_equals_path_json(cli, tmp_path, path, goal):
    if goal == "point":
        path, _ = goal_point_scene(tmp_path, path)
    plan = assert_plan_or_same_failure(
        cli, tmp_path, path, dict(planner="rrt-connect", seed=2, smoothing=50),
        ["--planner", "rrt-connect", "--seed", "2", "--smoothing", "50"],
    )
    if plan is not None:
        assert plan.planner == "rrt-connect" and plan.stats["nodes"] > 0


def test_rrt_connect_range_and_discrete_edges(cli, tmp_path):
    path = ROOT / "scenes" / "polygons.toml"
    plan = assert_plan_or_same_failure(
        cli, tmp_path, path,
        dict(planner="rrt-connect", seed=4, range=0.3, edges="discrete", resolution=0.02),
        ["--planner", "rrt-connect", "--seed", "4", "--range", "0.3", "--edges", "discrete",
         "--resolution", "0.02"],
    )
    assert plan is not None
    with pytest.raises(ValueError, match="range"):
        cspace.Scene.load(path).plan(planner="rrt-connect", range=-1.0)


@pytest.mark.parametrize("path", [p for p in SCENES if cspace.Scene.load(p).dof == 2],
                         ids=lambda p: p.name)
def test_grid_equals_path_json(cli, tmp_path, path):
    plan = assert_plan_or_same_failure(
        cli, tmp_path, path, dict(planner="grid", grid_resolution=64),
        ["--planner", "grid"],  # cli_plan asks for a 64² grid
    )
    if plan is not None:
        assert plan.stats["samples"] == 64 * 64
        scene = cspace.Scene.load(path)
        np.testing.assert_array_equal(plan.configs[0], scene.start)
        # Paths are continuous (unwrapped): the last waypoint is the goal up to whole turns.
        turns = (plan.configs[-1] - scene.goal) / (2 * np.pi)
        np.testing.assert_allclose(turns, np.round(turns), atol=1e-12)


def test_grid_refusals(tmp_path):
    seed = cspace.Scene.seed()
    for kwargs, needle in [
        (dict(grid_resolution=1), "grid_resolution"),
        (dict(grid_resolution=5000), "grid_resolution"),
        (dict(samples=100), "samples"),
        (dict(smoothing=10), "smoothing"),
        (dict(goal_point=(0.5, 0.9)), "goal_point"),
    ]:
        with pytest.raises(ValueError, match=needle):
            seed.plan(planner="grid", **kwargs)
    with pytest.raises(ValueError, match="2-joint"):
        cspace.Scene.load(ROOT / "scenes" / "three-link.toml").plan(planner="grid")
    # Discs east and west of the base stop the first link both ways round: no path.
    walled = cspace.Scene.from_toml(WALLED, "walled.toml")
    with pytest.raises(cspace.PlanError, match="walled.toml: no path on the 64×64 grid"):
        walled.plan(planner="grid", grid_resolution=64)
    with pytest.raises(cspace.PlanError, match="no path"):
        walled.plan(samples=300)
    with pytest.raises(cspace.PlanError):
        walled.plan(planner="rrt-connect", time_limit=2.0)


def test_time_limit():
    seed = cspace.Scene.seed()
    with pytest.raises(cspace.PlanError, match="time limit of 1e-6 s"):
        seed.plan(samples=20000, time_limit=1e-6)
    with pytest.raises(cspace.PlanError, match="time limit"):
        seed.plan(planner="rrt-connect", time_limit=1e-9)
    with pytest.raises(cspace.PlanError, match="time limit"):
        seed.plan(planner="grid", time_limit=1e-9)
    # A generous limit changes nothing.
    assert_same = seed.plan(samples=300, seed=2, time_limit=600.0)
    np.testing.assert_array_equal(assert_same.configs, seed.plan(samples=300, seed=2).configs)
    for bad in [0.0, -1.0, float("nan"), float("inf"), 1e8]:
        with pytest.raises(ValueError, match="time_limit"):
            seed.plan(time_limit=bad)


def test_defaults_are_cspace_plans(cli, tmp_path):
    want, proc = cli_plan(cli, tmp_path, ROOT / "scenes" / "seed.toml")
    assert want is not None, proc.stderr
    assert_same_plan(cspace.Scene.load(ROOT / "scenes" / "seed.toml").plan(), want)


@pytest.mark.parametrize(
    "planner, edges", [("lazy-prm", "discrete"), ("prm-star", "certified"), ("prm", "discrete")]
)
def test_planners_and_edge_modes(cli, tmp_path, planner, edges):
    path = ROOT / "scenes" / "polygons.toml"
    want, proc = cli_plan(cli, tmp_path, path, "--planner", planner, "--edges", edges,
                          "--samples", "400", "--seed", "2", "--k", "8", "--smoothing", "50",
                          "--resolution", "0.02")
    assert want is not None, proc.stderr
    # Only the arguments that apply: PRM* chooses its own k, certified edges take no step.
    extra = {} if planner == "prm-star" else dict(k=8)
    if edges == "discrete":
        extra["resolution"] = 0.02
    plan = cspace.Scene.load(path).plan(planner=planner, edges=edges, samples=400, seed=2,
                                        smoothing=50, **extra)
    assert_same_plan(plan, want)


def test_goal_point_equals_cli(cli, tmp_path):
    seed = cspace.Scene.seed()
    tip = seed.joint_positions(seed.goal)[-1]
    text = seed.to_toml()
    lines = [l for l in text.splitlines() if not l.startswith("goal")]
    at = lines.index("[query]")
    lines.insert(at + 1, f"goal_point = [{float(tip[0])!r}, {float(tip[1])!r}]")
    path = tmp_path / "point.toml"
    path.write_text("\n".join(lines) + "\n")
    scene = cspace.Scene.load(path)
    assert scene.goal is None and scene.goal_point == (tip[0], tip[1])
    want, proc = cli_plan(cli, tmp_path, path, "--samples", "300", "--seed", "4")
    assert want is not None, proc.stderr
    plan = scene.plan(samples=300, seed=4)
    assert_same_plan(plan, want)
    end = scene.joint_positions(plan.configs[-1])[-1]
    assert np.hypot(*(end - tip)) < 1e-5
    # The same through arguments, on the seed scene.
    assert_same_plan(seed.plan(samples=300, seed=4, goal_point=tuple(tip)), want)


def test_plan_errors():
    seed = cspace.Scene.seed()
    with pytest.raises(cspace.PlanError, match="no path"):
        seed.plan(samples=2, k=1)
    bad = cspace.Scene.load(ROOT / "tests" / "bad-scenes" / "start-in-collision.toml")
    for planner in ["prm", "lazy-prm", "rrt-connect", "grid"]:
        with pytest.raises(cspace.PlanError, match="start configuration .* in collision"):
            bad.plan(planner=planner)
        with pytest.raises(cspace.PlanError, match="goal configuration .* in collision"):
            seed.plan(planner=planner, goal=[0.0, 0.0])
    for kwargs, needle in [
        (dict(samples=0), "samples"),
        (dict(k=0), "k"),
        (dict(samples=-3), "samples"),
        (dict(planner="rrt"), "planner"),
        (dict(range=0.2), "range"),
        (dict(grid_resolution=64), "grid_resolution"),
        (dict(planner="rrt-connect", samples=100), "samples"),
        (dict(planner="rrt-connect", k=3), "k"),
        (dict(smoothing=2_000_000), "smoothing"),
        (dict(goal_point=(float("nan"), 0.5)), "goal_point"),
        (dict(edges="sometimes"), "edges"),
        (dict(seed=-1), "seed"),
        (dict(start=[0.1]), "start"),
        (dict(goal=[0.1, float("nan")]), r"goal\[1\]"),
        (dict(goal=[1.0, 1.0], goal_point=(0.5, 0.5)), "goal"),
    ]:
        with pytest.raises(ValueError, match=needle):
            seed.plan(**kwargs)
    no_query = cspace.Scene.from_toml(
        "\n".join(l for l in seed.to_toml().splitlines()
                  if not l.startswith(("start", "goal", "[query]")))
    )
    assert no_query.start is None
    with pytest.raises(ValueError, match="no \\[query\\]"):
        no_query.plan()
    assert no_query.plan(start=seed.start, goal=seed.goal, samples=200).length > 0
