"""`python -m cspace.campaign` on a LocalCluster of 2 workers: one row per run, the same rows as
local `cspace plan` runs, failed runs as rows, Ctrl-C keeps the finished rows."""

import csv
import json
import os
import signal
import subprocess
import sys
import time

import pytest

import cspace
from cspace.campaign import COLUMNS, main, parse_ints, run_one

from conftest import ROOT, run_cli

SEED = ROOT / "scenes" / "seed.toml"
WRAP = ROOT / "scenes" / "wrap.toml"
BAD = ROOT / "tests" / "bad-scenes" / "start-in-collision.toml"


def read_rows(path):
    with open(path, newline="") as f:
        reader = csv.DictReader(f)
        assert reader.fieldnames == COLUMNS
        return list(reader)


def campaign(*args, **kw):
    return subprocess.run(
        [sys.executable, "-m", "cspace.campaign", *map(str, args)],
        cwd=ROOT, capture_output=True, text=True, timeout=300, **kw,
    )


def test_parse_ints():
    assert parse_ints("1-3,7", "--seeds") == [1, 2, 3, 7]
    assert parse_ints("5", "--seeds") == [5]
    for bad in ["", "a", "3-1", "-2", "1-"]:
        with pytest.raises(ValueError, match="--seeds"):
            parse_ints(bad, "--seeds")


def test_campaign_on_two_workers(cli, tmp_path):
    out = tmp_path / "results.csv"
    proc = campaign(SEED, WRAP, BAD, "--planners", "prm,lazy-prm", "--samples", "200,300",
                    "--seeds", "1-3", "--workers", "2", "--out", out)
    assert proc.returncode == 0, proc.stderr
    rows = read_rows(out)
    assert not (tmp_path / "results.csv.partial").exists()
    assert len(rows) == 3 * 2 * 2 * 3
    # Sorted by scene (in the order given), planner, samples, seed.
    assert [r["scene"] for r in rows[:12]] == ["seed"] * 12
    assert [(r["planner"], r["samples"], r["seed"]) for r in rows[:12]] == [
        (p, n, s) for p in ["prm", "lazy-prm"] for n in ["200", "300"] for s in ["1", "2", "3"]
    ]
    workers = {r["worker"] for r in rows}
    assert 1 <= len(workers) <= 2 and all(w.startswith("tcp://") for w in workers)
    # The start of this scene collides: each of its runs is a row with the error.
    failed = [r for r in rows if r["scene"] == "start-in-collision"]
    assert len(failed) == 12
    assert all(r["solved"] == "False" and "in collision" in r["error"] for r in failed)
    # Every other run is the row of a local `cspace plan` with the same seed.
    solved = [r for r in rows if r["solved"] == "True"]
    assert len(solved) == 24
    for r in solved[::5]:
        scene = SEED if r["scene"] == "seed" else WRAP
        plan_out = tmp_path / f"plan-{r['scene']}-{r['planner']}-{r['samples']}-{r['seed']}"
        run_cli(cli, "plan", scene, "--planner", r["planner"], "--samples", r["samples"],
                "--seed", r["seed"], "--frames", "2", "--grid-resolution", "64", "--out", plan_out)
        want = json.loads((plan_out / "path.json").read_text())
        assert float(r["length"]) == want["length"]
        assert int(r["collision_checks"]) == want["stats"]["collision_checks"]
        assert r["error"] == ""


def test_campaign_on_a_given_scheduler(tmp_path):
    from distributed import LocalCluster

    with LocalCluster(n_workers=2, threads_per_worker=1, dashboard_address=None) as cluster:
        out = tmp_path / "remote.csv"
        proc = campaign(SEED, "--samples", "150", "--seeds", "1-4", "--k", "6",
                        "--edges", "discrete", "--scheduler", cluster.scheduler_address,
                        "--out", out)
        assert proc.returncode == 0, proc.stderr
        rows = read_rows(out)
    assert len(rows) == 4
    scene = cspace.Scene.load(SEED)
    for r in rows:
        plan = scene.plan(samples=150, seed=int(r["seed"]), k=6, edges="discrete")
        assert float(r["length"]) == plan.length
        assert int(r["collision_checks"]) == plan.stats["collision_checks"]


def test_run_one_outside_dask_is_a_row():
    row = run_one(SEED.read_text(), "toml", str(SEED), "prm", 100, 3, {"k": 0})
    assert row["solved"] is False and "k" in row["error"] and row["worker"] == "local"
    row = run_one(SEED.read_text(), "toml", str(SEED), "prm", 100, 3, {})
    plan = cspace.Scene.seed().plan(samples=100, seed=3)
    assert row["solved"] is True and row["length"] == plan.length
    assert (row["nodes"], row["edges"]) == (plan.stats["nodes"], plan.stats["edges"])
    assert row["length_before_smoothing"] == plan.length_before_smoothing
    assert row["total_ms"] >= row["build_ms"] + row["query_ms"] + row["smooth_ms"] - 1e-6
    assert row["fingerprint"] == cspace.Scene.seed().fingerprint
    assert row["version"] == cspace.__version__ and row["host"]
    assert set(row) == set(COLUMNS)
    # A run that runs out of time keeps the time it took.
    row = run_one(SEED.read_text(), "toml", str(SEED), "prm", 3_000_000, 3, {"time_limit": 0.2})
    assert row["solved"] is False and "time limit" in row["error"] and row["total_ms"] >= 150


def test_bad_campaign_arguments(tmp_path, capsys):
    out = tmp_path / "x.csv"
    assert main([str(SEED), "--planners", "rrt-star", "--out", str(out)]) == 2
    assert "--planners" in capsys.readouterr().err
    assert main([str(SEED), "--seeds", "x", "--out", str(out)]) == 2
    assert main([str(ROOT / "tests" / "bad-scenes" / "empty.toml"), "--out", str(out)]) == 2
    assert "empty.toml" in capsys.readouterr().err
    assert not out.exists()


@pytest.mark.parametrize("sig, code", [(signal.SIGINT, 130), (signal.SIGTERM, 143)])
def test_ctrl_c_keeps_finished_rows(tmp_path, sig, code):
    out = tmp_path / "long.csv"
    partial = tmp_path / "long.csv.partial"
    proc = subprocess.Popen(
        [sys.executable, "-m", "cspace.campaign", str(SEED), "--samples", "3000",
         "--seeds", "1-400", "--workers", "2", "--out", str(out)],
        cwd=ROOT, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
        # As a background job of a shell script is started: SIGINT ignored.
        preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_IGN),
    )
    try:
        deadline = time.monotonic() + 120
        while time.monotonic() < deadline:
            if partial.exists() and len(partial.read_text().splitlines()) >= 3:
                break
            assert proc.poll() is None, proc.communicate()
            time.sleep(0.1)
        proc.send_signal(sig)
        _, err = proc.communicate(timeout=120)
    finally:
        if proc.poll() is None:
            proc.kill()
    assert proc.returncode == code, err
    assert "interrupted" in err
    rows = read_rows(out)
    assert 2 <= len(rows) < 400
    assert all(r["solved"] == "True" for r in rows)


def _group_alive(pgid):
    try:
        os.killpg(pgid, 0)
        return True
    except ProcessLookupError:
        return False


def test_ctrl_c_on_the_process_group_keeps_finished_rows(tmp_path):
    """A terminal's Ctrl-C signals the whole foreground process group: the campaign, the
    LocalCluster's nanny and worker processes alike. The rows already finished are kept, none
    of them is an error from a worker killed by the same signal, and nothing is left running."""
    out = tmp_path / "long.csv"
    partial = tmp_path / "long.csv.partial"
    proc = subprocess.Popen(
        [sys.executable, "-m", "cspace.campaign", str(SEED), "--samples", "3000",
         "--seeds", "1-400", "--workers", "2", "--out", str(out)],
        cwd=ROOT, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
        start_new_session=True,  # its own process group, as a shell's foreground job
    )
    pgid = proc.pid
    try:
        deadline = time.monotonic() + 120
        while time.monotonic() < deadline:
            if partial.exists() and len(partial.read_text().splitlines()) >= 3:
                break
            assert proc.poll() is None, proc.communicate()
            time.sleep(0.1)
        os.killpg(pgid, signal.SIGINT)
        _, err = proc.communicate(timeout=120)
        # The workers and nannies go with the campaign.
        deadline = time.monotonic() + 30
        while _group_alive(pgid) and time.monotonic() < deadline:
            time.sleep(0.1)
        assert not _group_alive(pgid), "processes of the campaign outlived it"
    finally:
        if _group_alive(pgid):
            os.killpg(pgid, signal.SIGKILL)
    assert proc.returncode == 130, err
    assert "interrupted" in err
    # No worker died of the signal (each would print its KeyboardInterrupt traceback, and the
    # results it held would be lost).
    assert "KeyboardInterrupt" not in err, err
    assert not partial.exists() and not (tmp_path / "long.csv.tmp").exists()
    rows = read_rows(out)
    assert 2 <= len(rows) < 400
    for r in rows:
        # Well formed: every column present, no extra fields (csv puts those under None).
        assert None not in r and all(v is not None for v in r.values()), r
        assert r["error"] == "" and r["solved"] == "True", r
        assert r["scene"] == "seed" and r["planner"] == "prm" and r["samples"] == "3000"
        assert float(r["length"]) > 0 and int(r["collision_checks"]) > 0
    seeds = [int(r["seed"]) for r in rows]
    assert seeds == sorted(set(seeds)) and all(1 <= s <= 400 for s in seeds)


def test_rrt_grid_and_lost_tasks_are_rows(tmp_path, monkeypatch):
    """rrt-connect and grid run once per seed (samples left empty) with their own options
    only; a task that raises (as when its worker dies) is a row with its error."""
    from distributed import Client, LocalCluster

    import cspace.campaign as campaign_module

    real = campaign_module.run_one

    def flaky(text, fmt, origin, planner, samples, seed, options):
        if seed == 2 and planner == "prm":
            raise RuntimeError("the worker went away")
        return real(text, fmt, origin, planner, samples, seed, options)

    monkeypatch.setattr(campaign_module, "run_one", flaky)
    out = tmp_path / "mixed.csv"
    options = {"k": 6, "smoothing": 20, "grid_resolution": 64, "time_limit": 60.0}
    with LocalCluster(n_workers=1, processes=False, dashboard_address=None) as cluster, \
            Client(cluster) as client:
        done = campaign_module.run_campaign(
            [SEED], ["prm", "rrt-connect", "grid"], [150], [1, 2], out, client, options)
    rows = read_rows(out)
    assert done == len(rows) == 6
    assert [(r["planner"], r["samples"], r["seed"]) for r in rows] == [
        ("prm", "150", "1"), ("prm", "150", "2"), ("rrt-connect", "", "1"),
        ("rrt-connect", "", "2"), ("grid", "", "1"), ("grid", "", "2")]
    lost = rows[1]
    assert lost["solved"] == "False" and lost["error"] == "RuntimeError: the worker went away"
    assert lost["scene"] == "seed"
    scene = cspace.Scene.load(SEED)
    want = {
        "prm": scene.plan(samples=150, seed=1, k=6, smoothing=20),
        "rrt-connect": scene.plan(planner="rrt-connect", seed=1, smoothing=20),
        "grid": scene.plan(planner="grid", grid_resolution=64),
    }
    for r in rows:
        if r is lost:
            continue
        assert r["solved"] == "True", r["error"]
        if r["seed"] == "1":
            assert float(r["length"]) == want[r["planner"]].length, r["planner"]


def test_a_signal_whose_interrupt_was_swallowed_still_stops_the_campaign(tmp_path, monkeypatch):
    """The handler's KeyboardInterrupt can land in a weakref callback or a destructor, where
    Python swallows it; the recorded signal then stops the campaign after the next row, and the
    finished rows are kept."""
    from distributed import Client, LocalCluster

    import cspace.campaign as campaign_module

    monkeypatch.setattr(campaign_module, "_signals", [signal.SIGINT])
    out = tmp_path / "stopped.csv"
    with LocalCluster(n_workers=1, processes=False, dashboard_address=None) as cluster, \
            Client(cluster) as client:
        with pytest.raises(KeyboardInterrupt):
            campaign_module.run_campaign(
                [SEED], ["prm"], [150], list(range(1, 41)), out, client, {"k": 6})
    rows = read_rows(out)
    assert 1 <= len(rows) < 40
    assert all(r["solved"] == "True" for r in rows)
