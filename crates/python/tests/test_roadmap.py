"""cspace.Roadmap: built once, queried many times; the same paths as `Scene.plan` and as the
CLI on its saved file; nodes and edges as arrays; the same roadmap on any thread count; pickle
and copy; argument errors; the grid planner's time limit."""

import copy
import json
import os
import pickle
import signal
import time

import numpy as np
import pytest

import cspace

from conftest import ROOT, run_cli

SEED = ROOT / "scenes" / "seed.toml"


@pytest.fixture(scope="module")
def seed_roadmap():
    return cspace.Roadmap(cspace.Scene.seed(), samples=300, seed=1)


def test_a_query_is_the_plan_of_the_same_run(seed_roadmap):
    scene = cspace.Scene.seed()
    plan = scene.plan(samples=300, seed=1)
    answer = seed_roadmap.query()
    np.testing.assert_array_equal(answer.configs, plan.configs)
    assert answer.length == plan.length and answer.planner == "prm"
    assert answer.stats["nodes"] == seed_roadmap.node_count == plan.stats["nodes"]
    assert answer.stats["collision_checks"] == plan.stats["collision_checks"]
    assert answer.scene == scene


def test_many_queries_on_one_roadmap_are_valid_paths(seed_roadmap):
    scene = seed_roadmap.scene
    exact = scene.checker("exact")
    free = [q for q in scene.sample(60, seed=4) if not exact.collides(q)]
    built = seed_roadmap.stats
    answered = 0
    for a, b in zip(free[::2], free[1::2]):
        try:
            plan = seed_roadmap.query(start=a, goal=b)
        except cspace.PlanError as e:
            assert "no path" in str(e) or "component" in str(e), e
            continue
        answered += 1
        # The waypoints run continuously (the short way round): the ends are the query's,
        # up to whole turns.
        for got, want in ((plan.configs[0], a), (plan.configs[-1], b)):
            turns = (got - want) / (2 * np.pi)
            np.testing.assert_allclose(turns, np.round(turns), atol=1e-12)
        for p, q in zip(plan.configs[:-1], plan.configs[1:]):
            assert exact.motion_valid(p, q)
        # The build is not repeated: the checks of a query come on top of the build's.
        assert plan.stats["build_ms"] == built["build_ms"]
        assert plan.stats["collision_checks"] > built["collision_checks"]
    assert answered >= 5
    # A goal point too.
    plan = seed_roadmap.query(goal_point=(0.3, 0.7))
    tip = scene.joint_positions(plan.configs[-1])[-1]
    assert np.hypot(tip[0] - 0.3, tip[1] - 0.7) < 1e-6


def test_nodes_and_edges_are_the_graph(seed_roadmap):
    nodes, edges = seed_roadmap.nodes, seed_roadmap.edges
    assert nodes.shape == (seed_roadmap.node_count, 2) and nodes.dtype == np.float64
    assert edges.shape == (seed_roadmap.edge_count, 2) and edges.dtype == np.int64
    assert len(seed_roadmap) == seed_roadmap.node_count == seed_roadmap.stats["nodes"]
    assert edges.min() >= 0 and edges.max() < len(nodes)
    assert np.all((nodes >= 0) & (nodes < 2 * np.pi))
    exact = seed_roadmap.scene.checker("exact")
    assert not exact.collides_many(nodes).any()
    for i, j in edges[::17]:
        assert exact.motion_valid(nodes[i], nodes[j])
    labels = seed_roadmap.components
    assert labels.shape == (len(nodes),)
    assert set(labels) == set(range(seed_roadmap.component_count))
    # An edge joins nodes of one component.
    assert np.all(labels[edges[:, 0]] == labels[edges[:, 1]])
    assert "Roadmap(planner=\"prm\"" in repr(seed_roadmap)


def test_the_same_roadmap_on_one_thread_or_two():
    scene = cspace.Scene.load(ROOT / "scenes" / "wrap.toml")
    one = cspace.Roadmap(scene, samples=400, seed=3, threads=1)
    two = cspace.Roadmap(scene, samples=400, seed=3, threads=2)
    assert (one.threads, two.threads) == (1, 2)
    np.testing.assert_array_equal(one.nodes, two.nodes)
    np.testing.assert_array_equal(one.edges, two.edges)
    np.testing.assert_array_equal(one.query().configs, two.query().configs)
    # And as Scene.plan on either.
    np.testing.assert_array_equal(
        scene.plan(samples=400, seed=3, threads=1).configs,
        scene.plan(samples=400, seed=3, threads=2).configs)


def test_pickle_and_copy(seed_roadmap):
    back = pickle.loads(pickle.dumps(seed_roadmap))
    np.testing.assert_array_equal(back.nodes, seed_roadmap.nodes)
    np.testing.assert_array_equal(back.edges, seed_roadmap.edges)
    assert back.scene == seed_roadmap.scene and back.planner == "prm"
    np.testing.assert_array_equal(back.query().configs, seed_roadmap.query().configs)
    for c in (copy.copy(seed_roadmap), copy.deepcopy(seed_roadmap)):
        assert c is not seed_roadmap
        np.testing.assert_array_equal(c.edges, seed_roadmap.edges)


def test_lazy_queries_check_their_edges_and_leave_the_copy_alone():
    scene = cspace.Scene.seed()
    lazy = cspace.Roadmap(scene, planner="lazy-prm", samples=300, seed=2)
    before = lazy.edge_count
    kept = copy.copy(lazy)
    plan = lazy.query(seed=2)
    exact = scene.checker("exact")
    for p, q in zip(plan.configs[:-1], plan.configs[1:]):
        assert exact.motion_valid(p, q)
    # The query dropped the colliding edges it met; the copy still has them.
    assert lazy.edge_count <= before and kept.edge_count == before
    assert plan.length == scene.plan(planner="lazy-prm", samples=300, seed=2).length


def test_the_file_is_the_clis(cli, tmp_path):
    scene = cspace.Scene.load(SEED)
    roadmap = cspace.Roadmap(scene, samples=250, seed=5, edges="discrete")
    assert roadmap.edge_mode == "discrete"
    text = roadmap.to_json()
    assert json.loads(text)["format"] == "cspace-roadmap"
    file = tmp_path / "roadmap.json"
    file.write_text(text)
    out = tmp_path / "plan"
    run_cli(cli, "plan", SEED, "--roadmap", file, "--edges", "discrete", "--samples", "250",
            "--seed", "5", "--frames", "2", "--out", out)
    want = json.loads((out / "path.json").read_text())
    got = roadmap.query(seed=5)
    assert got.length == want["length"]
    np.testing.assert_array_equal(got.configs, np.array(want["configs"]))
    # And the CLI's saved roadmap reads back here.
    saved = tmp_path / "saved.json"
    run_cli(cli, "plan", SEED, "--samples", "250", "--seed", "5", "--edges", "discrete",
            "--frames", "2", "--save-roadmap", saved, "--out", tmp_path / "plan2")
    loaded = cspace.Roadmap.from_json(saved.read_text(), scene)
    np.testing.assert_array_equal(loaded.nodes, roadmap.nodes)
    np.testing.assert_array_equal(loaded.edges, roadmap.edges)


def test_bad_arguments_name_themselves():
    scene = cspace.Scene.seed()
    cases = [
        (dict(planner="rrt-connect"), "planner"),
        (dict(planner="prm-star", k=5), "k"),
        (dict(samples=-1), "samples"),
        (dict(samples=2.5), "samples"),
        (dict(threads=0), "threads"),
        (dict(threads=True), "threads"),
        (dict(resolution=0.01), "resolution"),
        (dict(edges="exact"), "edges"),
        (dict(seed=-3), "seed"),
        (dict(time_limit=-1.0), "time_limit"),
    ]
    for kwargs, name in cases:
        with pytest.raises(ValueError, match=name):
            cspace.Roadmap(scene, samples=kwargs.pop("samples", 50), **kwargs)
    roadmap = cspace.Roadmap(scene, samples=50)
    with pytest.raises(ValueError, match="goal_point"):
        roadmap.query(goal_point="x")
    with pytest.raises(ValueError, match="smoothing"):
        roadmap.query(smoothing=-1)
    other = scene.with_obstacles(circles=[[0.1, 0.1, 0.05]])
    with pytest.raises(ValueError, match="not this scene's roadmap"):
        cspace.Roadmap.from_json(roadmap.to_json(), other)
    with pytest.raises(ValueError, match="text"):
        cspace.Roadmap.from_json("{}", scene)


def test_a_time_limit_stops_the_build():
    started = time.monotonic()
    with pytest.raises(cspace.PlanError, match="time limit"):
        cspace.Roadmap(cspace.Scene.seed(), samples=3_000_000, time_limit=0.2)
    assert time.monotonic() - started < 5


def test_the_grid_planner_keeps_its_time_limit():
    """The grid planner asks the time limit between the rows of its map and during A*, so a
    limit far below a big grid's time stops it (it used to build the whole map first)."""
    scene = cspace.Scene.seed()
    started = time.monotonic()
    with pytest.raises(cspace.PlanError, match="time limit"):
        scene.plan(planner="grid", grid_resolution=4096, time_limit=0.01)
    stopped = time.monotonic() - started
    # The same plan without a limit finishes (and takes longer than the limit did).
    started = time.monotonic()
    plan = scene.plan(planner="grid", grid_resolution=1024)
    assert plan.stats["build_ms"] > 0 and len(plan) >= 2
    assert stopped < 5


@pytest.mark.skipif(not hasattr(os, "fork"), reason="needs os.fork")
def test_a_fork_after_a_call_on_own_threads_finishes():
    """The calling thread's own pool (threads=n) is rebuilt in a forked child as the shared one
    is: the child's copy of it has no threads."""
    scene = cspace.Scene.seed()
    want = cspace.Roadmap(scene, samples=200, seed=2, threads=2).edges
    read, write = os.pipe()
    pid = os.fork()
    if pid == 0:
        try:
            got = cspace.Roadmap(scene, samples=200, seed=2, threads=2).edges
            ok = np.array_equal(got, want) and len(scene.plan(samples=100, threads=1)) > 1
            os.write(write, b"1" if ok else b"0")
        finally:
            os._exit(0)
    os.close(write)
    deadline = time.monotonic() + 120
    while not os.waitpid(pid, os.WNOHANG)[0]:
        if time.monotonic() > deadline:
            os.kill(pid, signal.SIGKILL)
            pytest.fail("the forked child hung")
        time.sleep(0.05)
    assert os.read(read, 1) == b"1"
    os.close(read)


def test_threads_of_scene_plan_name_themselves():
    scene = cspace.Scene.seed()
    for bad in [0, -1, 2.0, "2", 10**6]:
        with pytest.raises(ValueError, match="threads"):
            scene.plan(samples=50, threads=bad)
    assert len(scene.plan(samples=100, threads=None)) >= 2
