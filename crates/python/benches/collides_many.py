"""collides_many against a Python loop over collides, and against `cspace compare`'s ns/check.

    python crates/python/benches/collides_many.py [--scene scenes/seed.toml] [--n 1000000]
        [--cli target/release/cspace]

Both sides check the same configurations: `Scene.sample(n, seed=1)` draws what
`cspace compare --samples n --seed 1` draws. Prints one Markdown table row per back end:
ns per configuration of a Python loop over the rows of the (n, dof) array
(`[chk.collides(q) for q in Q]`), of the same loop over plain lists (the cheapest argument),
of collides_many (best of 3), the speed-ups, compare's ns/check (one thread, best round) and
collides_many's ratio to it. A second table gives CPU time (all threads) per configuration,
which a loaded machine inflates far less than wall time, and the speed-up it implies on two
free cores (loop CPU / (collides_many CPU / 2)).
"""

import argparse
import json
import os
import subprocess
import time
from pathlib import Path

import cspace

ROOT = Path(__file__).resolve().parents[3]


def best_of(f, rounds=3):
    """The best wall time and the best process CPU time (all threads) of `rounds` calls."""
    best, best_cpu = float("inf"), float("inf")
    for _ in range(rounds):
        t, c = time.perf_counter(), time.process_time()
        f()
        best = min(best, time.perf_counter() - t)
        best_cpu = min(best_cpu, time.process_time() - c)
    return best, best_cpu


def main():
    p = argparse.ArgumentParser()
    p.add_argument("--scene", type=Path, default=ROOT / "scenes" / "seed.toml")
    p.add_argument("--n", type=int, default=1_000_000)
    default_cli = Path(os.environ.get("CARGO_TARGET_DIR", ROOT / "target")) / "release" / "cspace"
    p.add_argument("--cli", type=Path, default=default_cli)
    args = p.parse_args()

    scene = cspace.Scene.load(args.scene)
    Q = scene.sample(args.n, seed=1)
    rows = Q.tolist()  # the loop gets plain lists: the cheapest argument for collides
    compare = json.loads(
        subprocess.run(
            [str(args.cli), "compare", str(args.scene), "--samples", str(args.n), "--seed", "1", "--json"],
            check=True, capture_output=True, text=True,
        ).stdout
    )
    print(f"scene `{scene.name}`, {args.n} configurations, {os.cpu_count()} cores")
    print("| back end | loop over rows ns/config | loop over lists ns/config | collides_many ns/config "
          "| speed-up (rows; lists) | compare ns/check | collides_many / compare |")
    print("| --- | ---: | ---: | ---: | ---: | ---: | ---: |")
    cpu_rows = []
    for backend in cspace.BACKENDS:
        chk = scene.checker(backend)
        collides = chk.collides
        rounds = 1 if args.n >= 10**6 else 3
        loop_rows, loop_rows_cpu = best_of(lambda: [collides(q) for q in Q], rounds)
        loop, loop_cpu = best_of(lambda: [collides(q) for q in rows], rounds)
        many, many_cpu = best_of(lambda: chk.collides_many(Q))
        cpu_rows.append((backend, *(t / args.n * 1e9 for t in (loop_rows_cpu, loop_cpu, many_cpu))))
        hits = int(chk.collides_many(Q).sum())
        assert hits == compare["backends"][backend]["collisions"], (backend, hits)
        rows_ns, loop_ns, many_ns = (t / args.n * 1e9 for t in (loop_rows, loop, many))
        cmp_ns = compare["backends"][backend]["ns_per_check"]
        print(f"| {backend} | {rows_ns:.0f} | {loop_ns:.0f} | {many_ns:.1f} "
              f"| {rows_ns / many_ns:.1f}×; {loop_ns / many_ns:.1f}× | {cmp_ns:.1f} | {many_ns / cmp_ns:.2f} |")
    print()
    print("| back end | loop over rows CPU ns/config | loop over lists CPU ns/config | collides_many CPU ns/config (2 threads) "
          "| speed-up on 2 free cores (rows; lists) |")
    print("| --- | ---: | ---: | ---: | ---: |")
    for backend, rows_cpu, loop_cpu, many_cpu in cpu_rows:
        print(f"| {backend} | {rows_cpu:.0f} | {loop_cpu:.0f} | {many_cpu:.1f} "
              f"| {rows_cpu / (many_cpu / 2):.1f}×; {loop_cpu / (many_cpu / 2):.1f}× |")


if __name__ == "__main__":
    main()
