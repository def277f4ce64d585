#!/usr/bin/env bash
# Every speed goal of the issues, measured in one sitting (BENCHMARKS.md "Current figures").
# Needs: the release binaries (`cargo build --release --examples --bin cspace`,
# `cargo build --release -p cspace-bench --example seed_checks`,
# `cargo build --release -p cspace-map --example timing`), OMPL 1.5 and g++ for the OMPL side
# (Debian: `apt-get install libompl-dev g++`; skipped when absent), and for the Python row a
# Python with the `cspace` module installed (`PYTHON=/path/to/venv/bin/python`; skipped when
# unset). Run from the workspace root on a quiet machine: `benches/goals.sh | tee goals.log`.
set -u
cd "$(dirname "$0")/.."
T="${CARGO_TARGET_DIR:-target}/release"
C=$T/cspace
E=$T/examples
ompl() { if pkg-config --exists ompl 2>/dev/null; then python3 benches/ompl/run.py "$@"; else echo "(OMPL not installed: skipped)"; fi; }
echo "== machine"; date -u; nproc; grep -m1 "model name" /proc/cpuinfo; rustc --version; uptime
echo "== compare seed (3 runs)"
for i in 1 2 3; do $C compare --samples 100000; done
echo "== compare clutter7"
$C compare scenes/clutter7.toml --samples 20000
echo "== seed_checks (interleaved)"
$E/seed_checks 200000
echo "== bench collision"
out="$(mktemp -d)"; echo "collision figure: $out/collision.png"
$C bench collision scenes/seed.toml scenes/clutter7.toml --samples 20000 --out "$out"
cat "$out/collision.csv"
echo "== scale_timing (the issue measures this goal with criterion: cargo bench --bench scale -- --warm-up-time 1 --measurement-time 2)"
$E/scale_timing 200
echo "== volume 256^3"
$E/volume_timing 256 7
echo "== map timing"
$E/timing
echo "== PRM build, 5000 milestones"
$E/build_timing seed 5000 discrete 7
$E/build_timing clutter7 5000 discrete 5
echo "== OMPL PRM build, 5000 milestones"
ompl build scenes/seed-relative.toml 5000 --seeds 5
ompl build scenes/clutter7.toml 5000 --seeds 3
echo "== threads at 20000 milestones"
for r in 1 2 1 2 1 2; do echo "threads $r"; RAYON_NUM_THREADS=$r $E/build_timing seed 20000 discrete 5; done
for r in 1 2 1 2; do echo "threads $r"; RAYON_NUM_THREADS=$r $E/build_timing clutter7 20000 discrete 2; done
echo "== RRT-Connect first solution"
$E/rrt_timing 200
echo "== OMPL RRTConnect first solution"
ompl rrtc-first scenes/seed-relative.toml --seeds 21
ompl rrtc-first scenes/clutter7.toml --seeds 21
echo "== OMPL RRTConnect first solution, warm (as rrt_timing times cspace: runs in one process)"
ompl rrtc-warm scenes/seed-relative.toml 200 --seeds 3
ompl rrtc-warm scenes/clutter7.toml 200 --seeds 3
echo "== OMPL PRM first solution"
ompl prm-first scenes/seed-relative.toml --seeds 11
ompl prm-first scenes/clutter7.toml --seeds 11
echo "== python collides_many"
if [ -n "${PYTHON:-}" ]; then "$PYTHON" crates/python/benches/collides_many.py --scene scenes/seed.toml --n 1000000 --cli "$C"; else echo "(PYTHON unset: skipped)"; fi
echo "== done"; date -u; uptime
