"""As a researcher uses the package: forked workers after parallel calls, Ctrl-C in a long
plan, pickled and copied objects, arguments of every kind, a validity test of one's own."""

import copy
import math
import multiprocessing
import os
import pickle
import signal
import sys
import threading
import time

import numpy as np
import pytest

import cspace

TAU = 2 * math.pi


@pytest.fixture(scope="module")
def seed():
    return cspace.Scene.seed()


def _work(seed_value):
    scene = cspace.Scene.seed()
    Q = scene.sample(20_000, seed=seed_value)
    hits = int(scene.checker("exact").collides_many(Q).sum())
    plan = scene.plan(samples=150, seed=seed_value)
    return hits, len(plan)


@pytest.mark.skipif(sys.platform != "linux", reason="fork is the Linux start method")
def test_a_forked_pool_after_parallel_calls_finishes(seed):
    # Parallel work in the parent first: its thread pool exists when the children are forked.
    want = [_work(s) for s in (1, 2, 3)]
    ctx = multiprocessing.get_context("fork")
    with ctx.Pool(2) as pool:
        result = pool.map_async(_work, [1, 2, 3])
        assert result.get(timeout=120) == want


@pytest.mark.skipif(not hasattr(os, "fork"), reason="needs os.fork")
def test_a_bare_fork_after_parallel_calls_finishes(seed):
    Q = seed.sample(50_000, seed=4)
    want = seed.checker("exact").collides_many(Q)
    read, write = os.pipe()
    pid = os.fork()
    if pid == 0:  # the child: parallel calls must not wait for the parent's threads
        try:
            got = seed.checker("exact").collides_many(Q)
            ok = np.array_equal(got, want) and len(seed.plan(samples=100)) > 1
            os.write(write, b"1" if ok else b"0")
        finally:
            os._exit(0)
    os.close(write)
    deadline = time.monotonic() + 120
    while True:
        done, status = os.waitpid(pid, os.WNOHANG)
        if done:
            break
        if time.monotonic() > deadline:
            os.kill(pid, signal.SIGKILL)
            pytest.fail("the forked child hung")
        time.sleep(0.05)
    assert os.read(read, 1) == b"1"
    os.close(read)


@pytest.mark.skipif(sys.platform == "win32", reason="SIGINT to oneself")
def test_sigint_stops_a_long_plan_within_a_second(seed):
    # Python's own Ctrl-C handler, whatever this process inherited: a shell that starts a job in
    # the background (`./.ci/run &`) starts it with SIGINT ignored, and Python then installs no
    # handler, so the signal would never reach the plan.
    inherited = signal.signal(signal.SIGINT, signal.default_int_handler)
    timer = threading.Timer(0.5, os.kill, (os.getpid(), signal.SIGINT))
    started = time.monotonic()
    timer.start()
    try:
        with pytest.raises(KeyboardInterrupt):
            seed.plan(samples=3_000_000)
    finally:
        timer.cancel()
        signal.signal(signal.SIGINT, inherited)
    assert time.monotonic() - started < 0.5 + 1.0
    # The module still works afterwards.
    assert len(seed.plan(samples=200)) > 1


def test_checkers_and_plans_pickle_and_copy(seed):
    Q = seed.sample(300, seed=5)
    for chk in [seed.checker("tree", depth=3), seed.checker("exact"), seed.checker("parry")]:
        again = pickle.loads(pickle.dumps(chk))
        assert (again.backend, again.depth) == (chk.backend, chk.depth)
        np.testing.assert_array_equal(again.collides_many(Q), chk.collides_many(Q))
        assert copy.copy(chk) is chk and copy.deepcopy(chk) is chk
    plan = seed.plan(samples=200)
    again = pickle.loads(pickle.dumps(plan))
    assert again.to_dict() == plan.to_dict() and again.scene == seed
    np.testing.assert_array_equal(again.configs, plan.configs)
    assert copy.deepcopy(plan) is plan
    bare = cspace.Plan.from_json(plan.to_json())
    assert bare.scene is None and bare.to_dict() == plan.to_dict()
    with pytest.raises(ValueError, match="text"):
        cspace.Plan.from_json("{}")
    with pytest.raises(ValueError, match="scene"):
        cspace.Plan.from_json(plan.to_json(), scene=cspace.Scene([1.0], (0, 0)))


@pytest.mark.parametrize(
    "kwargs, needle",
    [
        (dict(samples=2.5), r"samples: 2\.5: expected an integer, got a float"),
        (dict(samples=10**30), r"samples: 10{30}|samples: 1000000000000000000000000000000: too large"),
        (dict(samples=10**50), r"samples: .*far too large"),
        (dict(samples="100"), "samples: '100': expected an integer, got a str"),
        (dict(samples=True), "samples: True: expected an integer, got a bool"),
        (dict(seed=1.5), "seed: 1.5: expected an integer"),
        (dict(k=3.0), "k: 3.0: expected an integer"),
        (dict(time_limit="soon"), "time_limit: expected a number, got a str"),
        (dict(planner="prm-star", k=5), "k: the prm-star planner takes no `k`"),
        (dict(resolution=0.05), r"resolution: the step of discrete edges: give it with edges=\"discrete\""),
        (dict(goal_point=[0.2]), "goal_point: expected a 1-D sequence of 2 numbers"),
        (dict(goal_point="ab"), "goal_point"),
        (dict(vectorized=True), "vectorized: says how `validity` is called"),
        (dict(validity=3, edges="discrete"), "validity: expected a callable"),
        (dict(validity=lambda q: True), "validity: a validity test plans with edges=\"discrete\" only"),
    ],
)
def test_plan_argument_errors_name_the_argument(seed, kwargs, needle):
    with pytest.raises(ValueError, match=needle):
        seed.plan(**kwargs)


def test_sequences_and_numpy_scalars_are_accepted(seed):
    tip = seed.joint_positions(seed.goal)[-1]
    a = seed.plan(samples=200, seed=3, goal_point=tuple(tip))
    b = seed.plan(samples=np.int64(200), seed=np.uint8(3), goal_point=[float(tip[0]), float(tip[1])])
    c = seed.plan(samples=200, seed=3, goal_point=np.array(tip))
    assert a.to_dict()["configs"] == b.to_dict()["configs"] == c.to_dict()["configs"]
    np.testing.assert_array_equal(seed.cspace_map(resolution=16, joints=[0, 1]),
                                  seed.cspace_map(resolution=16, joints=(0, 1)))
    np.testing.assert_array_equal(seed.cspace_map(resolution=16, joints=np.array([0, 1])),
                                  seed.cspace_map(resolution=16))


def test_arguments_that_do_not_apply_are_refused(seed):
    with pytest.raises(ValueError, match="depth: the exact back end has no depth"):
        seed.checker("exact", depth=3)
    with pytest.raises(ValueError, match="depth: the parry back end has no depth"):
        seed.cspace_map(resolution=8, backend="parry", depth=2)
    with pytest.raises(ValueError, match=r"joints: expected two joint indices"):
        seed.cspace_map(resolution=8, joints=[0, 1, 2])


BAND = (2.0, 2.4)  # of θ2


def outside_band(q):
    return not (BAND[0] <= q[1] % TAU <= BAND[1])


def dense(scene, configs, step=0.002):
    """The path's configurations every `step` radians, the short way round."""
    out = []
    for a, b in zip(configs[:-1], configs[1:]):
        d = (np.asarray(b) - a + math.pi) % TAU - math.pi
        n = max(2, int(np.linalg.norm(d) / step) + 1)
        out.extend(a + t * d for t in np.linspace(0, 1, n))
    return np.array(out)


@pytest.mark.parametrize("planner", ["prm", "lazy-prm", "rrt-connect"])
def test_a_band_the_validity_test_forbids_is_never_crossed(seed, planner):
    # The seed query goes from θ2 = π/2 to θ2 = π: the short way crosses the band.
    free = seed.plan(planner=planner, edges="discrete", seed=2)
    if planner != "rrt-connect":  # (RRT-Connect's seed-2 tree happens to go the long way)
        assert any(not outside_band(q) for q in dense(seed, free.configs))
    calls = []

    def valid(q):
        calls.append(threading.get_ident())
        assert q.shape == (2,) and q.dtype == np.float64
        return outside_band(q)

    plan = seed.plan(planner=planner, edges="discrete", seed=2, validity=valid)
    assert calls
    path = dense(seed, plan.configs)
    # Discrete edges are checked every `resolution` radians (0.01 by default): no motion
    # gets further into the band than one step.
    margin = 0.011
    assert all(not (BAND[0] + margin <= q[1] % TAU <= BAND[1] - margin) for q in path)
    assert seed.checker("exact").collides_many(plan.configs).sum() == 0
    # The vectorized form gives the same plan.
    vec = seed.plan(planner=planner, edges="discrete", seed=2, vectorized=True,
                    validity=lambda Q: np.array([outside_band(q) for q in Q]))
    assert vec.to_dict()["configs"] == plan.to_dict()["configs"]


def test_an_exception_in_the_validity_test_propagates_as_itself(seed):
    class Mine(Exception):
        pass

    seen = []

    def boom(q):
        seen.append(1)
        if len(seen) > 50:
            raise Mine("from the user's test")
        return True

    with pytest.raises(Mine, match="from the user's test"):
        seed.plan(edges="discrete", samples=500, validity=boom)
    with pytest.raises(ZeroDivisionError):
        seed.plan(planner="rrt-connect", edges="discrete", validity=lambda q: 1 / 0)


def test_the_grid_planner_refuses_a_validity_test(seed):
    # Its map is built from link tests, which a configuration test cannot answer.
    with pytest.raises(ValueError, match="validity: the grid planner"):
        seed.plan(planner="grid", validity=outside_band)


def test_a_validity_test_that_refuses_the_start_is_a_plan_error(seed):
    with pytest.raises(cspace.PlanError, match="start"):
        seed.plan(edges="discrete", validity=lambda q: abs(q[0] - seed.start[0]) > 1e-6)


def test_primitives_a_planner_author_expects(seed):
    exact = seed.checker("exact")
    start, goal = seed.start, seed.goal
    near = start + np.array([0.05, -0.05])
    for edges in ("certified", "discrete"):
        assert exact.motion_valid(start, near, edges=edges)
        # The straight motion from start to goal passes through a C-obstacle (the plans bend).
        assert not exact.motion_valid(start, goal, edges=edges)
    assert not exact.motion_valid([0.0, 0.0], near)  # an end in collision
    with pytest.raises(ValueError, match="edges: .*cannot certify|edges: .*clearance"):
        seed.checker("tree").motion_valid(start, near)
    assert seed.checker("tree").motion_valid(start, near, edges="discrete", resolution=0.01)
    with pytest.raises(ValueError, match="resolution: the step of discrete edges"):
        exact.motion_valid(start, near, resolution=0.1)
    with pytest.raises(ValueError, match=r"b\[1\]"):
        exact.motion_valid(start, [0.0, math.nan])
    Q = seed.sample(500, seed=6)
    c = exact.clearance_many(Q)
    assert c.shape == (500,) and c.dtype == np.float64
    np.testing.assert_array_equal(c, [exact.clearance(q) for q in Q])
    np.testing.assert_array_equal(c == 0, exact.collides_many(Q))
    with pytest.raises(ValueError, match="clearance_many: the tree back end"):
        seed.checker("tree").clearance_many(Q)
    P = seed.joint_positions(Q)
    assert P.shape == (500, 3, 2)
    np.testing.assert_array_equal(P[7], seed.joint_positions(Q[7]))
    np.testing.assert_array_equal(seed.joint_positions(Q[:3].tolist()), P[:3])
    with pytest.raises(ValueError, match=r"q\[1\]\[0\]"):
        seed.joint_positions(np.array([[0.0, 0.0], [math.inf, 0.0]]))
