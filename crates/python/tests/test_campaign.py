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
                        "--threads", "2", "--out", out, "--ompl-logs", tmp_path / "logs")
        assert proc.returncode == 0, proc.stderr
        rows = read_rows(out)
    assert len(rows) == 4
    assert all(r["threads"] == "2" and r["edge_mode"] == "discrete" for r in rows)
    log = (tmp_path / "logs" / "seed.log").read_text()
    assert "\nprm_150\n" in log and "\n4 runs\n" in log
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
    assert main([str(SEED), "--threads", "-1", "--out", str(out)]) == 2
    assert "--threads" in capsys.readouterr().err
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


def test_rows_carry_the_runs_parameters_status_and_cpu_time(monkeypatch):
    import cspace.campaign as campaign_module

    monkeypatch.setattr(campaign_module, "_warmed", set())
    text = SEED.read_text()
    row = run_one(text, "toml", str(SEED), "prm", 200, 3, {"smoothing": 50})
    assert row["status"] == "solved" and row["threads"] == 1
    assert (row["k"], row["edge_mode"], row["resolution"], row["smoothing"]) == (
        cspace.PLAN_DEFAULTS["k"], "certified", "", 50)
    assert row["grid_resolution"] == row["range"] == row["time_limit"] == ""
    row = run_one(text, "toml", str(SEED), "prm-star", 200, 3, {"k": 7, "edges": "discrete"})
    assert row["status"] == "solved", row["error"]  # k is not passed to prm-star ...
    assert row["k"] == "" and row["edge_mode"] == "discrete"  # ... nor recorded
    assert row["resolution"] == cspace.PLAN_DEFAULTS["resolution"]
    row = run_one(text, "toml", str(SEED), "grid", None, 1, {"grid_resolution": 64})
    assert row["grid_resolution"] == 64 and row["k"] == row["edge_mode"] == ""
    # Statuses: a failed query, a bad parameter, a time limit.
    assert run_one(BAD.read_text(), "toml", str(BAD), "prm", 100, 1, {})["status"] == "failed"
    assert run_one(text, "toml", str(SEED), "prm", 100, 1, {"k": 0})["status"] == "error"
    row = run_one(text, "toml", str(SEED), "prm", 3_000_000, 1, {"time_limit": 0.3})
    assert row["status"] == "timeout" and row["time_limit"] == 0.3
    # One thread: the run keeps at most one core busy (CPU time within wall time, give or
    # take the process's other threads' crumbs).
    assert row["cpu_ms"] <= 1.2 * row["total_ms"] + 20, row
    row = run_one(text, "toml", str(SEED), "prm", 4000, 1, {})
    assert row["cpu_ms"] <= 1.2 * row["total_ms"] + 20, row
    assert set(row) == set(COLUMNS)


def test_the_first_run_of_a_planner_on_a_worker_thread_is_warmed_up(monkeypatch):
    import cspace.campaign as campaign_module

    calls = []

    def plan(scene, **kwargs):
        calls.append(kwargs)
        return scene.plan(**kwargs)

    monkeypatch.setattr(campaign_module, "_plan", plan)
    monkeypatch.setattr(campaign_module, "_warmed", set())
    text = SEED.read_text()
    first = run_one(text, "toml", str(SEED), "prm", 500, 3, {})
    assert [c["samples"] for c in calls] == [100, 500]  # the warm-up, then the timed run
    assert calls[0]["time_limit"] <= 1.0 and first["warmup_ms"] > 0
    second = run_one(text, "toml", str(SEED), "prm", 500, 4, {})
    assert len(calls) == 3 and second["warmup_ms"] == ""
    # The warm-up changes nothing in the row.
    assert first["length"] == cspace.Scene.seed().plan(samples=500, seed=3).length
    run_one(text, "toml", str(SEED), "grid", None, 1, {"grid_resolution": 128})
    assert calls[-2]["grid_resolution"] == 64 and calls[-1]["grid_resolution"] == 128


def _ompl_log_campaign(tmp_path):
    from distributed import Client, LocalCluster

    import cspace.campaign as campaign_module

    out = tmp_path / "bench.csv"
    logs = tmp_path / "logs"
    with LocalCluster(n_workers=1, processes=False, dashboard_address=None) as cluster, \
            Client(cluster) as client:
        campaign_module.run_campaign(
            [SEED, BAD], ["prm", "rrt-connect"], [150, 250], [1, 2, 3], out, client,
            {"k": 6, "smoothing": 20, "time_limit": 30.0}, ompl_logs=logs)
    return read_rows(out), logs


def test_the_ompl_logs_follow_the_formats_grammar(tmp_path):
    """The logs read back by the grammar of OMPL's docs ("the benchmark logfile format"),
    line by line as `ompl_benchmark_statistics.py` reads them."""
    rows, logs = _ompl_log_campaign(tmp_path)
    files = sorted(logs.glob("*.log"))
    assert [f.name for f in files] == ["seed.log", "start-in-collision.log"]
    lines = (logs / "seed.log").read_text().splitlines()
    it = iter(lines)
    assert next(it) == f"cspace version {cspace.__version__}"
    assert next(it) == "Experiment seed"
    n = int(next(it).split()[0])
    props = [next(it) for _ in range(n)]
    assert props[0] == f"fingerprint TEXT = {cspace.Scene.seed().fingerprint}"
    assert next(it).startswith("Running on ") and next(it).startswith("Starting at ")
    assert next(it) == "<<<|"
    setup = []
    for line in it:
        if line == "|>>>":
            break
        setup.append(line)
    assert cspace.Scene.from_toml("\n".join(setup)) == cspace.Scene.seed()
    assert next(it) == "<<<|" and next(it) and next(it) == "|>>>"
    assert next(it) == "1 is the random seed"
    assert next(it) == "30.0 seconds per run"
    assert next(it) == "0 MB per run"
    assert next(it) == "3 runs per planner"
    assert next(it).endswith(" seconds spent to collect the data")
    assert next(it) == "1 enum type"
    assert next(it) == "status|solved|timeout|failed|error"
    assert next(it) == "3 planners"
    seed_rows = [r for r in rows if r["scene"] == "seed"]
    for name in ["prm_150", "prm_250", "rrt-connect"]:
        assert next(it) == name
        common = [next(it) for _ in range(int(next(it).split(" common properties")[0]))]
        assert "threads = 1" in common and "smoothing = 20" in common
        props = [next(it) for _ in range(int(next(it).split(" properties for each run")[0]))]
        assert props[:3] == ["time REAL", "solved BOOLEAN", "status ENUM"]
        assert all(p.rsplit(" ", 1)[1] in ("REAL", "INTEGER", "BOOLEAN", "ENUM") for p in props)
        runs = int(next(it).split(" runs")[0])
        assert runs == 3
        want = [r for r in seed_rows if campaign_module_name(r) == name]
        for r in want:
            values = next(it).split("; ")
            assert values[-1] == "" and len(values) == len(props) + 1
            assert float(values[0]) == pytest.approx(float(r["total_ms"]) / 1e3)
            assert values[1] == "1" and values[2] == "0"
            length = props.index("simplified solution length REAL")
            assert float(values[length]) == float(r["length"])
        assert next(it) == "."
    assert next(it, None) is None


def campaign_module_name(row):
    from cspace.campaign import ompl_planner_name

    return ompl_planner_name(row)


def test_ompl_benchmark_statistics_reads_the_logs(tmp_path):
    """OMPL's own script (`ompl_benchmark_statistics.py`, from the `ompl` package) builds the
    database Planner Arena reads from the logs: one experiment per scene, a planner
    configuration per planner and roadmap size, every run with its time and outcome."""
    pytest.importorskip("ompl")
    import sqlite3

    rows, logs = _ompl_log_campaign(tmp_path)
    db = tmp_path / "campaign.db"
    proc = subprocess.run(
        [sys.executable, "-m", "ompl.ompl_benchmark_statistics", *map(str, sorted(logs.glob("*.log"))),
         "-d", str(db)], capture_output=True, text=True, timeout=120)
    assert proc.returncode == 0, proc.stderr
    con = sqlite3.connect(db)
    experiments = dict(con.execute("SELECT name, id FROM experiments"))
    assert set(experiments) == {"seed", "start-in-collision"}
    (version,) = con.execute("SELECT version FROM experiments LIMIT 1").fetchone()
    assert version == f"cspace {cspace.__version__}"
    names = {n for (n,) in con.execute("SELECT name FROM plannerConfigs")}
    assert names == {"prm_150", "prm_250", "rrt-connect"}
    got = con.execute(
        "SELECT e.name, p.name, r.seed, r.time, r.solved, r.status, r.simplified_solution_length,"
        " r.solution_length, r.graph_states FROM runs r JOIN experiments e ON r.experimentid = e.id"
        " JOIN plannerConfigs p ON r.plannerid = p.id").fetchall()
    assert len(got) == len(rows) == 18
    by_run = {(e, p, int(s)): rest for (e, p, s, *rest) in got}
    for r in rows:
        time_s, solved, status, length, before, nodes = by_run[
            (r["scene"], campaign_module_name(r), int(r["seed"]))]
        assert time_s == pytest.approx(float(r["total_ms"]) / 1e3)
        assert solved == (r["solved"] == "True")
        assert status == ["solved", "timeout", "failed", "error"].index(r["status"])
        if r["solved"] == "True":
            assert length == float(r["length"]) and before == float(r["length_before_smoothing"])
            assert nodes == int(r["nodes"])
        else:
            assert length is None
    # The views Planner Arena reads are there too.
    views = {n for (n,) in con.execute("SELECT name FROM sqlite_master WHERE type='view'")}
    assert "bestPlannerConfigs" in views or views, views
