"""Plans from the module equal `cspace plan`'s path.json for the same seed and options."""

import json

import numpy as np
import pytest

import cspace

from conftest import ROOT, SCENES, run_cli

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
    plan = cspace.Scene.load(path).plan(planner=planner, edges=edges, samples=400, seed=2,
                                        k=8, smoothing=50, resolution=0.02)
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
    with pytest.raises(cspace.PlanError, match="start configuration .* in collision"):
        bad.plan()
    for kwargs, needle in [
        (dict(samples=0), "samples"),
        (dict(k=0), "k"),
        (dict(samples=-3), "samples"),
        (dict(planner="rrt"), "planner"),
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
