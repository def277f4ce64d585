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
    version, host

``total_ms`` is the wall time of the whole ``Scene.plan`` call (build, query and smoothing;
a run that timed out or failed keeps its time); ``fingerprint`` is the scene's geometry
digest, ``version`` the package's, ``host`` the machine that ran it.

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
import socket
import sys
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
]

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
    return {k: v for k, v in options.items() if k in takes}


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
    further ``Scene.plan`` arguments, of which the planner's own are passed on."""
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
    started = None
    try:
        load = cspace.Scene.from_json if scene_format == "json" else cspace.Scene.from_toml
        scene = load(scene_text, origin)
        row["scene"] = scene.name
        row["fingerprint"] = scene.fingerprint
        kwargs = planner_options(planner, options)
        if samples is not None:
            kwargs["samples"] = samples
        started = time.perf_counter()
        plan = scene.plan(planner=planner, seed=seed, **kwargs)
        row["total_ms"] = 1e3 * (time.perf_counter() - started)
        stats = plan.stats
        row.update(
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
        row.setdefault("scene", Path(origin).stem)
        row["error"] = f"{type(e).__name__}: {e}"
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
) -> int:
    """Runs every combination on ``client`` (a ``distributed.Client``) and writes ``out``.

    Returns the number of rows written. Scenes are read and checked here first, so a bad file
    fails the campaign before any run (``cspace.SceneError``). On ``KeyboardInterrupt`` the
    rows already finished are kept in ``out`` and the interrupt propagates.
    """
    from distributed import as_completed

    options = dict(options or {})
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
    futures = [
        client.submit(run_one, *job, options, pure=False, key=f"cspace-run-{token}-{i}")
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
                    row = {
                        "scene": scene_names[origin], "planner": planner,
                        "samples": "" if n is None else n, "seed": seed, "solved": False,
                        "length": "", "build_ms": "", "query_ms": "", "collision_checks": "",
                        "worker": "", "error": f"{type(e).__name__}: {e}",
                    }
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
        finally:
            # The runs not finished, in one message: a `cancel()` per future is a round trip to
            # the scheduler each, which after Ctrl-C kept a campaign of 400 runs waiting ~10 s.
            client.cancel(futures)
    return done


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
            args.scenes, planners, samples, seeds, args.out, client, options, progress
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
