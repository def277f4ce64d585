"""Benchmark campaigns on Dask: many independent planning runs, one CSV row each.

    python -m cspace.campaign SCENE... --planners prm,lazy-prm --samples 1000,5000 \\
        --seeds 1-20 --out results.csv [--scheduler tcp://host:8786]

Every combination of scene × planner × samples × seed is one Dask task (``rrt-connect`` and
``grid`` build no roadmap: one task per scene and seed, ``samples`` left empty). Without
``--scheduler`` the tasks run on a ``distributed.LocalCluster`` on this machine; with one, the
same command runs them on that cluster (its workers need this package installed; the scene
files are sent to them as text). Options not given take ``cspace plan``'s defaults, and a run
gives the same row wherever it runs: the same seed plans the same path as a local
``cspace plan --seed``.

The CSV has one row per run, sorted by scene, planner, samples and seed::

    scene, planner, samples, seed, solved, length, build_ms, query_ms, collision_checks,
    worker, error, total_ms, smooth_ms, nodes, edges, length_before_smoothing, fingerprint,
    version, host, status, k, edge_mode, resolution, max_draws, smoothing, range,
    grid_resolution, time_limit, threads, cpu_ms, warmup_ms

``total_ms`` is the wall time of the whole ``Scene.plan`` call (build, query and smoothing;
a run that timed out or failed keeps its time) and ``cpu_ms`` the process's CPU time meanwhile
(``cpu_ms / total_ms`` is the number of cores the run kept busy); ``fingerprint`` is the
scene's geometry digest, ``version`` the package's, ``host`` the machine that ran it;
``status`` is ``solved``, ``timeout`` (the time limit ran out), ``failed`` (no path, a start
in collision) or ``error`` (a bad parameter, a lost task). The parameters the run planned with
follow, each the value given or ``cspace plan``'s default (``cspace.PLAN_DEFAULTS``), empty
where the planner takes no such parameter (``range`` empty: RRT-Connect's automatic range;
``time_limit`` empty: none).

Each run plans on ``--threads`` threads (default 1, so that runs side by side on a worker do
not share cores and their times compare), and the first run of each planner in a worker is
preceded by an untimed warm-up (a small plan of the same kind: the thread pool started, the
code paged in), whose time is the row's ``warmup_ms``.

``--ompl-logs DIR`` also writes the campaign as OMPL benchmark logs, one ``DIR/SCENE.log``
per scene, which ``ompl_benchmark_statistics.py`` turns into the database Planner Arena reads
(see :func:`write_ompl_logs`).

A failed run (no path, a start in collision, a bad parameter) is a row with ``solved`` false
and its ``error``, not a lost campaign. Rows are written to ``OUT.partial`` as runs finish;
at the end, or on Ctrl-C or SIGTERM (which keep the rows already written and exit 130 or 143),
they are sorted into ``OUT``. The LocalCluster's workers ignore SIGINT, so a terminal's Ctrl-C,
which signals them too, reaches only the campaign, which then closes the cluster.
"""

from __future__ import annotations

import argparse
import csv
import os
import re
import signal
import platform
import socket
import sys
import threading
import time
import uuid
from pathlib import Path
from typing import Any, Dict, List, Optional, Sequence

import cspace

COLUMNS = [
    "scene",
    "planner",
    "samples",
    "seed",
    "solved",
    "length",
    "build_ms",
    "query_ms",
    "collision_checks",
    "worker",
    "error",
    # What a benchmarker compares runs by (appended: the columns above keep their places).
    "total_ms",
    "smooth_ms",
    "nodes",
    "edges",
    "length_before_smoothing",
    "fingerprint",
    "version",
    "host",
    # The run's outcome and parameters, its CPU time and its worker's warm-up.
    "status",
    "k",
    "edge_mode",
    "resolution",
    "max_draws",
    "smoothing",
    "range",
    "grid_resolution",
    "time_limit",
    "threads",
    "cpu_ms",
    "warmup_ms",
]

# Each run's thread count unless `--threads` says otherwise: one, so that the runs a worker
# runs side by side do not share cores (a "1-thread" worker planning on every core measured
# CPU/wall 0.47 before).
DEFAULT_THREADS = 1

PLANNERS = ["prm", "prm-star", "lazy-prm", "rrt-connect", "grid"]

# The planners that build a roadmap of `samples` nodes; the others run once per seed (their
# rows leave `samples` empty).
ROADMAP_PLANNERS = {"prm", "prm-star", "lazy-prm"}

# The options of `Scene.plan` each planner takes (the campaign passes each run only these).
PLANNER_OPTIONS = {
    "roadmap": {"k", "edges", "resolution", "max_draws", "smoothing", "time_limit"},
    "rrt-connect": {"range", "edges", "resolution", "smoothing", "time_limit"},
    "grid": {"grid_resolution", "time_limit"},
}


def planner_options(planner: str, options: Dict[str, Any]) -> Dict[str, Any]:
    """The part of ``options`` that ``planner`` takes."""
    takes = PLANNER_OPTIONS["roadmap" if planner in ROADMAP_PLANNERS else planner]
    if planner == "prm-star":
        takes = takes - {"k"}
    return {k: v for k, v in options.items() if k in takes}


def run_parameters(planner: str, kwargs: Dict[str, Any], threads: Optional[int]) -> Dict[str, Any]:
    """The row's parameter columns: each parameter ``planner`` takes, as given in ``kwargs``
    or ``cspace plan``'s default; empty for those it does not take."""
    defaults = cspace.PLAN_DEFAULTS
    takes = PLANNER_OPTIONS["roadmap" if planner in ROADMAP_PLANNERS else planner]
    if planner == "prm-star":
        takes = takes - {"k"}
    out: Dict[str, Any] = {
        name: "" for name in ["k", "edge_mode", "resolution", "max_draws", "smoothing", "range",
                              "grid_resolution", "time_limit"]
    }
    for name in ["k", "smoothing", "grid_resolution"]:
        if name in takes:
            out[name] = kwargs.get(name, defaults[name])
    if "edges" in takes:
        out["edge_mode"] = kwargs.get("edges") or defaults["edges"]
        if out["edge_mode"] == "discrete":
            out["resolution"] = kwargs.get("resolution", defaults["resolution"])
    for name in ["max_draws", "range", "time_limit"]:
        if name in takes and kwargs.get(name) is not None:
            out[name] = kwargs[name]
    out["threads"] = "" if threads is None else threads
    return out


# The (process, thread, planner) triples that have warmed up (see `_warm_up`).
_warmed: set = set()


def _plan(scene, **kwargs):
    """``scene.plan(**kwargs)`` (a seam for the tests)."""
    return scene.plan(**kwargs)


def _warm_up(scene, planner: str, seed: int, kwargs: Dict[str, Any]) -> Optional[float]:
    """Before the first run of ``planner`` on this thread of this process: a small untimed plan
    of the same kind (at most 100 samples, a 64² grid, a second at most), so that the timed run
    does not pay for starting the thread pool and paging the code in. Returns its time in ms,
    or ``None`` when this thread has warmed up already. Its outcome does not matter."""
    key = (os.getpid(), threading.get_ident(), planner)
    if key in _warmed:
        return None
    _warmed.add(key)
    small = dict(kwargs)
    if "samples" in small:
        small["samples"] = min(int(small["samples"]), 100)
    if planner == "grid":
        small["grid_resolution"] = min(int(small.get("grid_resolution", 512)), 64)
    small["time_limit"] = min(float(small.get("time_limit") or 1.0), 1.0)
    started = time.perf_counter()
    try:
        _plan(scene, planner=planner, seed=seed, **small)
    except Exception:  # a warm-up that fails warmed up all the same
        pass
    return 1e3 * (time.perf_counter() - started)


def _status(error: BaseException) -> str:
    if isinstance(error, cspace.PlanError):
        return "timeout" if "time limit" in str(error) else "failed"
    return "error"


def parse_ints(text: str, what: str) -> List[int]:
    """``"1-3,7"`` → ``[1, 2, 3, 7]``: comma-separated non-negative integers and inclusive
    ranges."""
    out: List[int] = []
    for part in text.split(","):
        m = re.fullmatch(r"\s*(\d+)\s*(?:-\s*(\d+)\s*)?", part)
        if not m or (m.group(2) is not None and int(m.group(2)) < int(m.group(1))):
            raise ValueError(
                f"{what}: `{part.strip()}` is not a non-negative integer or a range like 1-20"
            )
        lo = int(m.group(1))
        hi = int(m.group(2)) if m.group(2) is not None else lo
        out.extend(range(lo, hi + 1))
    return out


def run_one(
    scene_text: str,
    scene_format: str,
    origin: str,
    planner: str,
    samples: Optional[int],
    seed: int,
    options: Dict[str, Any],
) -> Dict[str, Any]:
    """One planning run, as a CSV row. Never raises for a failed run: the row says why.

    ``samples`` is the roadmap size (``None`` for a planner without one); ``options`` are
    further ``Scene.plan`` arguments, of which the planner's own are passed on, and
    ``options["threads"]`` the run's thread count (default :data:`DEFAULT_THREADS`; ``None``:
    every core)."""
    row: Dict[str, Any] = {
        "planner": planner,
        "samples": "" if samples is None else samples,
        "seed": seed,
        "solved": False,
        "length": "",
        "build_ms": "",
        "query_ms": "",
        "collision_checks": "",
        "worker": _worker_name(),
        "error": "",
        "version": cspace.__version__,
        "host": socket.gethostname(),
    }
    threads = options.get("threads", DEFAULT_THREADS)
    started = None
    try:
        load = cspace.Scene.from_json if scene_format == "json" else cspace.Scene.from_toml
        scene = load(scene_text, origin)
        row["scene"] = scene.name
        row["fingerprint"] = scene.fingerprint
        kwargs = planner_options(planner, options)
        row.update(run_parameters(planner, kwargs, threads))
        if samples is not None:
            kwargs["samples"] = samples
        kwargs["threads"] = threads
        warmup = _warm_up(scene, planner, seed, kwargs)
        row["warmup_ms"] = "" if warmup is None else warmup
        cpu = time.process_time()
        started = time.perf_counter()
        plan = _plan(scene, planner=planner, seed=seed, **kwargs)
        row["total_ms"] = 1e3 * (time.perf_counter() - started)
        row["cpu_ms"] = 1e3 * (time.process_time() - cpu)
        stats = plan.stats
        row.update(
            status="solved",
            solved=True,
            length=plan.length,
            build_ms=stats["build_ms"],
            query_ms=stats["query_ms"],
            collision_checks=stats["collision_checks"],
            smooth_ms=stats["smooth_ms"],
            nodes=stats["nodes"],
            edges=stats["edges"],
            length_before_smoothing=plan.length_before_smoothing,
        )
    except Exception as e:  # a failed run is a row, whatever failed
        if started is not None:  # a run that timed out (or failed) keeps its time
            row["total_ms"] = 1e3 * (time.perf_counter() - started)
            row["cpu_ms"] = 1e3 * (time.process_time() - cpu)
        row.setdefault("scene", Path(origin).stem)
        row["status"] = _status(e)
        row["error"] = f"{type(e).__name__}: {e}"
    for name in COLUMNS:
        row.setdefault(name, "")
    return row


def _worker_name() -> str:
    try:
        from distributed import get_worker

        return str(get_worker().address)
    except (ImportError, ValueError):
        return "local"


def _sort_key(scene_order: Dict[str, int], planners: Sequence[str]):
    def key(row: Dict[str, str]):
        return (
            scene_order.get(row["scene"], len(scene_order)),
            row["scene"],
            planners.index(row["planner"]) if row["planner"] in planners else len(planners),
            int(row["samples"]) if row["samples"] else -1,
            int(row["seed"]),
        )

    return key


def _finish(partial: Path, out: Path, key) -> int:
    """Sorts the rows of ``partial`` into ``out`` (staged and renamed); returns the row count."""
    with open(partial, newline="") as f:
        rows = list(csv.DictReader(f))
    rows.sort(key=key)
    staged = out.with_name(out.name + ".tmp")
    with open(staged, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=COLUMNS)
        w.writeheader()
        w.writerows(rows)
    os.replace(staged, out)
    partial.unlink()
    return len(rows)


def run_campaign(
    scenes: Sequence[Path],
    planners: Sequence[str],
    samples: Sequence[int],
    seeds: Sequence[int],
    out: Path,
    client,
    options: Optional[Dict[str, Any]] = None,
    progress=None,
    ompl_logs: Optional[Path] = None,
) -> int:
    """Runs every combination on ``client`` (a ``distributed.Client``) and writes ``out``
    (and, with ``ompl_logs``, the OMPL benchmark logs of its rows there:
    :func:`write_ompl_logs`).

    Returns the number of rows written. Scenes are read and checked here first, so a bad file
    fails the campaign before any run (``cspace.SceneError``). On ``KeyboardInterrupt`` the
    rows already finished are kept in ``out`` (and the logs) and the interrupt propagates.
    """
    from distributed import as_completed

    options = dict(options or {})
    started = time.strftime("%Y-%m-%d %H:%M:%S")
    texts = []
    scene_order: Dict[str, int] = {}
    scene_names: Dict[str, str] = {}
    for path in scenes:
        path = Path(path)
        scene = cspace.Scene.load(path)  # refuses a bad file with the CLI's message
        scene_order.setdefault(scene.name, len(scene_order))
        scene_names[str(path)] = scene.name
        fmt = "json" if path.suffix.lower() == ".json" else "toml"
        texts.append((path.read_text(), fmt, str(path)))
    jobs = [
        (text, fmt, origin, planner, n, seed)
        for (text, fmt, origin) in texts
        for planner in planners
        for n in (samples if planner in ROADMAP_PLANNERS else [None])
        for seed in seeds
    ]
    out = Path(out)
    partial = out.with_name(out.name + ".partial")
    key = _sort_key(scene_order, list(planners))
    # Keys unique to this campaign: two campaigns on one scheduler never share a task.
    token = uuid.uuid4().hex[:12]
    # The function by its importable name: run as `python -m cspace.campaign` this module is
    # `__main__`, whose functions Dask pickles by value with a fresh copy of their globals per
    # task (then every run would warm up anew).
    import cspace.campaign as module

    futures = [
        client.submit(module.run_one, *job, options, pure=False, key=f"cspace-run-{token}-{i}")
        for i, job in enumerate(jobs)
    ]
    job_of = {f.key: job for f, job in zip(futures, jobs)}
    done = 0
    try:
        with open(partial, "w", newline="") as f:
            w = csv.DictWriter(f, fieldnames=COLUMNS)
            w.writeheader()
            f.flush()
            for future in as_completed(futures):
                try:
                    row = future.result()
                except Exception as e:  # the task itself was lost (a worker died): a row too
                    text, fmt, origin, planner, n, seed = job_of[future.key]
                    row = dict.fromkeys(COLUMNS, "")
                    row.update({
                        "scene": scene_names[origin], "planner": planner,
                        "samples": "" if n is None else n, "seed": seed, "solved": False,
                        "status": "error", "error": f"{type(e).__name__}: {e}",
                    })
                w.writerow(row)
                f.flush()
                # The row is written: the scheduler may forget the result (else every result of
                # the campaign stays in the workers' memory to its end).
                future.release()
                done += 1
                if progress:
                    progress(done, len(jobs))
                if _signals:
                    # `main`'s handler raises KeyboardInterrupt where the signal lands; where
                    # that is a weakref callback or a destructor, Python swallows it ("Exception
                    # ignored in ..."), so the signal is also recorded and acted on here.
                    raise KeyboardInterrupt(_signals[0])
    finally:
        try:
            if partial.exists():
                _finish(partial, out, key)
                if ompl_logs is not None:
                    write_ompl_logs(read_rows(out), ompl_logs, {
                        scene_names[origin]: text for (text, _, origin) in texts}, started)
        finally:
            # The runs not finished, in one message: a `cancel()` per future is a round trip to
            # the scheduler each, which after Ctrl-C kept a campaign of 400 runs waiting ~10 s.
            client.cancel(futures)
    return done



# OMPL's benchmark log format (its docs' "benchmark logfile format", read by
# `ompl_benchmark_statistics.py` into the SQLite database Planner Arena shows). A run property
# is "name TYPE"; its name becomes a column of that database as it stands, so it has letters,
# digits and spaces only.
OMPL_STATUS = ["solved", "timeout", "failed", "error"]
OMPL_RUN_PROPERTIES = [
    # (property, type, the row's column, scale)
    ("time", "REAL", "total_ms", 1e-3),
    ("solved", "BOOLEAN", "solved", None),
    ("status", "ENUM", "status", None),
    ("solution length", "REAL", "length_before_smoothing", None),
    ("simplified solution length", "REAL", "length", None),
    ("simplification time", "REAL", "smooth_ms", 1e-3),
    ("graph states", "INTEGER", "nodes", None),
    ("graph motions", "INTEGER", "edges", None),
    ("collision checks", "INTEGER", "collision_checks", None),
    ("build time", "REAL", "build_ms", 1e-3),
    ("query time", "REAL", "query_ms", 1e-3),
    ("cpu time", "REAL", "cpu_ms", 1e-3),
    ("seed", "INTEGER", "seed", None),
]
# The parameters that make a planner configuration (OMPL's "common properties").
OMPL_PLANNER_PARAMETERS = ["samples", "k", "edge_mode", "resolution", "max_draws", "smoothing",
                           "range", "grid_resolution", "time_limit", "threads"]


def _ompl_value(row: Dict[str, Any], column: str, scale: Optional[float]) -> str:
    value = row.get(column, "")
    if value is None or value == "":
        return ""
    if column == "status":
        return str(OMPL_STATUS.index(value)) if value in OMPL_STATUS else ""
    if column == "solved":
        return "1" if str(value) == "True" else "0"
    if scale is not None:
        return repr(float(value) * scale)
    return str(value)


def ompl_planner_name(row: Dict[str, Any]) -> str:
    """The planner configuration's name in the OMPL log: the planner, and for a roadmap
    planner its samples (``prm_1000``), so that Planner Arena, which lists configurations by
    name, keeps roadmap sizes apart."""
    samples = str(row.get("samples", ""))
    return f"{row['planner']}_{samples}" if samples else str(row["planner"])


def write_ompl_logs(
    rows: Sequence[Dict[str, Any]],
    directory: Path,
    scene_texts: Optional[Dict[str, str]] = None,
    started: Optional[str] = None,
) -> List[Path]:
    """Writes ``rows`` (a campaign's, as :func:`run_one` makes them or as read back from its
    CSV) as OMPL benchmark logs: one ``directory/SCENE.log`` per scene, an experiment named after
    the scene whose planners are the campaign's planner configurations (planner, samples and the
    parameters; :func:`ompl_planner_name`) and whose runs are their rows, in the CSV's order.

    ``ompl_benchmark_statistics.py DIR/*.log -d campaign.db`` then builds the database Planner
    Arena reads. ``scene_texts`` (scene name → its file's text) is recorded as each experiment's
    setup; ``started`` (``YYYY-MM-DD HH:MM:SS``) as its date, by default now. Returns the files
    written."""
    directory = Path(directory)
    directory.mkdir(parents=True, exist_ok=True)
    started = started or time.strftime("%Y-%m-%d %H:%M:%S")
    scenes: Dict[str, List[Dict[str, Any]]] = {}
    for row in rows:
        scenes.setdefault(str(row["scene"]), []).append(row)
    written = []
    for scene, runs in scenes.items():
        configs: Dict[tuple, List[Dict[str, Any]]] = {}
        for row in runs:
            settings = tuple((p, str(row.get(p, ""))) for p in OMPL_PLANNER_PARAMETERS
                             if str(row.get(p, "")) != "")
            configs.setdefault((ompl_planner_name(row), settings), []).append(row)
        limits = {str(r.get("time_limit", "")) for r in runs}
        limit = float(limits.pop()) if len(limits) == 1 and "" not in limits else float("inf")
        total = sum(float(r["total_ms"]) for r in runs if str(r.get("total_ms", "")) != "") / 1e3
        seeds = [int(r["seed"]) for r in runs if str(r.get("seed", "")) != ""]
        first = runs[0]
        text = (scene_texts or {}).get(scene) or (
            f"cspace scene {scene}, fingerprint {first.get('fingerprint', '')}\n")
        lines = [
            f"cspace version {first.get('version') or cspace.__version__}",
            f"Experiment {_one_word(scene)}",
            "2 experiment properties",
            f"fingerprint TEXT = {_one_word(str(first.get('fingerprint', '')) or 'unknown')}",
            f"host TEXT = {_one_word(str(first.get('host', '')) or 'unknown')}",
            f"Running on {_one_word(str(first.get('host', '')) or 'unknown')}",
            f"Starting at {started}",
            "<<<|",
            *_multiline(text),
            "|>>>",
            "<<<|",
            f"{platform.platform()}; {platform.processor() or platform.machine()}; "
            f"{os.cpu_count()} CPUs",
            "|>>>",
            f"{min(seeds) if seeds else 0} is the random seed",
            f"{limit!r} seconds per run",
            "0 MB per run",
            f"{max(len(v) for v in configs.values())} runs per planner",
            f"{total!r} seconds spent to collect the data",
            "1 enum type",
            "status|" + "|".join(OMPL_STATUS),
            f"{len(configs)} planners",
        ]
        for (name, settings), config_runs in configs.items():
            lines.append(name)
            lines.append(f"{len(settings)} common properties")
            lines.extend(f"{p} = {v}" for p, v in settings)
            lines.append(f"{len(OMPL_RUN_PROPERTIES)} properties for each run")
            lines.extend(f"{p} {t}" for p, t, _, _ in OMPL_RUN_PROPERTIES)
            lines.append(f"{len(config_runs)} runs")
            for row in config_runs:
                lines.append("".join(_ompl_value(row, c, k) + "; "
                                     for _, _, c, k in OMPL_RUN_PROPERTIES))
            lines.append(".")
        path = directory / f"{_file_name(scene)}.log"
        staged = path.with_name(path.name + ".tmp")
        staged.write_text("\n".join(lines) + "\n")
        os.replace(staged, path)
        written.append(path)
    return written


def _one_word(text: str) -> str:
    """The log's names end at the first whitespace: one word."""
    return re.sub(r"\s+", "_", text.strip()) or "unnamed"


def _file_name(scene: str) -> str:
    return re.sub(r"[^A-Za-z0-9._-]+", "_", scene) or "scene"


def _multiline(text: str) -> List[str]:
    """A multi-line value's lines; none may close the value early."""
    return [("  " + l if l.startswith("|>>>") else l) for l in text.splitlines()]


def read_rows(path: Path) -> List[Dict[str, str]]:
    """A campaign's CSV as rows (strings)."""
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def main(argv: Optional[Sequence[str]] = None) -> int:
    parser = argparse.ArgumentParser(
        prog="python -m cspace.campaign",
        description="Plan every scene × planner × samples × seed combination as a Dask task; "
        "one CSV row per run.",
    )
    parser.add_argument("scenes", nargs="+", type=Path, metavar="SCENE", help="scene files (TOML or JSON)")
    parser.add_argument("--planners", default="prm", help=f"comma-separated: {', '.join(PLANNERS)} (default prm)")
    parser.add_argument("--samples", default="1000", help="comma-separated roadmap sizes (default 1000)")
    parser.add_argument("--seeds", default="1", help="seeds: 1-20, or 1,2,5 (default 1)")
    parser.add_argument("--out", type=Path, required=True, help="the CSV to write")
    parser.add_argument("--scheduler", help="a Dask scheduler address, e.g. tcp://host:8786 (default: a LocalCluster here)")
    parser.add_argument("--workers", type=int, help="LocalCluster worker processes (default: Dask's choice)")
    # The rest of `cspace plan`'s options: passed on only when given.
    parser.add_argument("--k", type=int, help="neighbours per node")
    parser.add_argument("--edges", choices=["certified", "discrete"], help="edge validation")
    parser.add_argument("--resolution", type=float, help="step of discrete edge checks (rad)")
    parser.add_argument("--max-draws", type=int, help="most configurations sampling may draw")
    parser.add_argument("--smoothing", type=int, help="random shortcut attempts")
    parser.add_argument("--range", type=float, help="RRT-Connect's longest extension (rad)")
    parser.add_argument("--grid-resolution", type=int, help="C-space samples per joint of the grid planner")
    parser.add_argument("--time-limit", type=float, help="seconds before a run gives up (a failed row)")
    parser.add_argument("--threads", type=int, default=DEFAULT_THREADS,
                        help=f"threads each run plans on (default {DEFAULT_THREADS}; 0: every core)")
    parser.add_argument("--ompl-logs", type=Path, metavar="DIR",
                        help="also write OMPL benchmark logs (DIR/SCENE.log) for Planner Arena")
    args = parser.parse_args(argv)

    try:
        planners = [p.strip() for p in args.planners.split(",") if p.strip()]
        for p in planners:
            if p not in PLANNERS:
                raise ValueError(f"--planners: unknown planner `{p}`: expected {', '.join(PLANNERS)}")
        samples = parse_ints(args.samples, "--samples")
        seeds = parse_ints(args.seeds, "--seeds")
        if args.workers is not None and args.workers < 1:
            raise ValueError("--workers: at least 1")
        if args.threads < 0:
            raise ValueError("--threads: 0 (every core) or a number of threads")
        for path in args.scenes:
            cspace.Scene.load(path)
    except ValueError as e:
        print(f"error: {e}", file=sys.stderr)
        return 2
    options = {
        name: getattr(args, name)
        for name in ["k", "edges", "resolution", "max_draws", "smoothing", "range",
                     "grid_resolution", "time_limit"]
        if getattr(args, name) is not None
    }
    options["threads"] = args.threads or None

    from distributed import Client, LocalCluster

    cluster = None
    if args.scheduler:
        client = Client(args.scheduler)
    else:
        # A terminal's Ctrl-C signals the whole process group, the LocalCluster's worker
        # processes too. Killed by it, they would print tracebacks and lose finished results
        # (which Dask then recomputes, or reports as lost tasks). They are spawned with SIGINT
        # ignored, which a new process inherits, so this process alone handles Ctrl-C: it keeps
        # the finished rows and closes the cluster, which stops the workers.
        ignored = signal.signal(signal.SIGINT, signal.SIG_IGN)
        try:
            cluster = LocalCluster(
                n_workers=args.workers, threads_per_worker=1, dashboard_address=None
            )
        finally:
            signal.signal(signal.SIGINT, ignored)
        client = Client(cluster)
    per_scene = sum(len(samples) if p in ROADMAP_PLANNERS else 1 for p in planners)
    total = len(args.scenes) * per_scene * len(seeds)
    print(f"campaign: {total} runs on {client.scheduler.address}", file=sys.stderr)

    def progress(done: int, total: int) -> None:
        if done == total or done % max(1, total // 20) == 0:
            print(f"  {done}/{total} runs", file=sys.stderr)

    code = 0
    # Ctrl-C and SIGTERM (a batch system's timeout) stop the campaign and keep the finished rows,
    # also when the shell started it with SIGINT ignored (a background job).
    _signals.clear()
    previous = {sig: signal.signal(sig, _interrupt) for sig in (signal.SIGINT, signal.SIGTERM)}
    try:
        rows = run_campaign(
            args.scenes, planners, samples, seeds, args.out, client, options, progress,
            ompl_logs=args.ompl_logs,
        )
        if _signals:
            # Interrupted after the last run, or the KeyboardInterrupt was swallowed: every row is
            # written, but the exit status still says what happened.
            raise KeyboardInterrupt(_signals[0])
        print(f"wrote {rows} rows to {args.out}", file=sys.stderr)
    except KeyboardInterrupt as e:
        sig = e.args[0] if e.args and isinstance(e.args[0], int) else signal.SIGINT
        print(f"interrupted: kept the finished runs in {args.out}", file=sys.stderr)
        code = 128 + int(sig)
    finally:
        for sig, handler in previous.items():
            signal.signal(sig, handler)
        client.close()
        if cluster is not None:
            cluster.close()
    return code


# The signals `main`'s handler received (SIGINT, SIGTERM), first first.
_signals: list = []


def _interrupt(signum, frame):
    _signals.append(signum)
    raise KeyboardInterrupt(signum)


if __name__ == "__main__":
    sys.exit(main())
