"""Plan.trajectory: within the limits, at rest at both ends, equal to `cspace plan
--trajectory`'s CSV, certified with certified edges, and as fast as TOPP-RA (the `toppra`
package) on the same geometric path."""

import json

import numpy as np
import pytest

import cspace

from conftest import ROOT, run_cli

SCENES = ["seed.toml", "three-link.toml", "clutter7.toml"]


def _plan(name, **kwargs):
    scene = cspace.Scene.load(ROOT / "scenes" / name)
    return scene, scene.plan(seed=1, **kwargs)


def _wrapped_equal(a, b):
    """The same angles up to whole turns."""
    turns = (np.asarray(a) - np.asarray(b)) / (2 * np.pi)
    return np.allclose(turns, np.round(turns), atol=1e-9)


@pytest.mark.parametrize("name", SCENES)
def test_limits_rest_and_certified_collision_free(name):
    scene, plan = _plan(name)
    tr = plan.trajectory(max_velocity=1.5, max_acceleration=[3.0] * scene.dof, dt=0.001)
    assert tr.certified
    assert tr.duration > 0 and tr.t[-1] == tr.duration and tr.t[0] == 0.0
    assert np.all(np.diff(tr.t) > 0) and np.all(np.diff(tr.t) <= 0.001 + 1e-12)
    assert tr.q.shape == tr.v.shape == tr.a.shape == (len(tr.t), scene.dof)
    assert np.all(np.abs(tr.v) <= 1.5 * (1 + 1e-6))
    assert np.all(np.abs(tr.a) <= 3.0 * (1 + 1e-6))
    # Time-optimal: some joint at a limit.
    assert np.abs(tr.v).max() > 1.5 * 0.99 or np.abs(tr.a).max() > 3.0 * 0.99
    np.testing.assert_array_equal(tr.q[0], scene.start)
    assert _wrapped_equal(tr.q[-1], plan.configs[-1])
    assert np.all(tr.v[0] == 0) and np.all(tr.v[-1] == 0)
    chk = scene.checker("exact")
    assert not chk.collides_many(tr.q).any()


def test_equals_the_cli_csv_and_json(cli, tmp_path):
    path = ROOT / "scenes" / "three-link.toml"
    out = tmp_path / "run"
    run_cli(
        cli, "plan", str(path), "--trajectory", "--max-velocity", "1,2,1.5", "--dt", "0.02",
        "--out", str(out),
    )
    scene = cspace.Scene.load(path)
    tr = scene.plan(seed=1).trajectory(max_velocity=[1, 2, 1.5], dt=0.02)
    rows = np.loadtxt(out / "trajectory.csv", delimiter=",", skiprows=1)
    np.testing.assert_array_equal(rows, np.column_stack([tr.t, tr.q, tr.v, tr.a]))
    header = (out / "trajectory.csv").read_text().splitlines()[0]
    assert header == "t,q0,q1,q2,v0,v1,v2,a0,a1,a2"
    report = json.loads((out / "trajectory.json").read_text())
    assert report["duration_s"] == tr.duration
    assert report["dt"] == 0.02
    assert report["max_velocity"] == [1.0, 2.0, 1.5]
    assert report["max_acceleration"] == [2.0, 2.0, 2.0]
    assert report["blend"] == tr.blend == 0.1
    assert report["certified"] is True
    assert len(report["samples"]) == len(tr.t)
    assert report["samples"][-1]["t"] == tr.duration


def test_bad_arguments_raise_value_error():
    _, plan = _plan("seed.toml")
    for kwargs, word in [
        ({"max_velocity": 0.0}, "max_velocity"),
        ({"max_velocity": [1.0]}, "max_velocity"),
        ({"max_acceleration": float("nan")}, "max_acceleration"),
        ({"max_acceleration": "fast"}, "max_acceleration"),
        ({"dt": 0.0}, "dt"),
        ({"blend": -1.0}, "blend"),
    ]:
        with pytest.raises(ValueError, match=word):
            plan.trajectory(**kwargs)


def test_blending_beats_stopping_and_discrete_edges_are_not_certified():
    _, plan = _plan("seed.toml")
    blended = plan.trajectory()
    stopped = plan.trajectory(blend=0.0)
    assert stopped.blends == 0 and stopped.stops == len(plan) - 2
    if len(plan) > 2:
        assert blended.duration < stopped.duration
    _, discrete = _plan("seed.toml", edges="discrete")
    assert not discrete.trajectory().certified


def _toppra_duration(q, vmax, amax):
    """TOPP-RA's duration along a dense cubic spline through the positions `q` (rows), by
    chord length."""
    ta = pytest.importorskip("toppra")
    import toppra.algorithm as algo
    import toppra.constraint as constraint

    ta.setup_logging("WARNING")
    steps = np.linalg.norm(np.diff(q, axis=0), axis=1)
    keep = np.concatenate([[True], steps > 1e-6])
    q = q[keep]
    s = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(q, axis=0), axis=1))])
    path = ta.SplineInterpolator(s, q)
    vlim = np.column_stack([-np.asarray(vmax), np.asarray(vmax)])
    alim = np.column_stack([-np.asarray(amax), np.asarray(amax)])
    instance = algo.TOPPRA(
        [constraint.JointVelocityConstraint(vlim), constraint.JointAccelerationConstraint(alim)],
        path,
        gridpoints=np.linspace(0, s[-1], 2001),
        parametrizer="ParametrizeConstAccel",
    )
    result = instance.compute_trajectory(0, 0)
    assert result is not None, "toppra found no parameterization"
    return result.duration


@pytest.mark.parametrize("name", SCENES)
def test_duration_within_two_percent_of_toppra(name):
    scene, plan = _plan(name)
    vmax = [1.0 + 0.25 * j for j in range(scene.dof)]
    amax = [2.0 - 0.2 * j for j in range(scene.dof)]
    tr = plan.trajectory(max_velocity=vmax, max_acceleration=amax, dt=0.001)
    # A stop at a corner is a kink that a spline through the positions would round off.
    assert tr.stops == 0, "the comparison needs every corner blended"
    reference = _toppra_duration(tr.q, vmax, amax)
    ratio = tr.duration / reference
    print(f"{name}: cspace {tr.duration:.4f} s, toppra {reference:.4f} s, ratio {ratio:.4f}")
    assert abs(ratio - 1.0) < 0.02, (tr.duration, reference)
