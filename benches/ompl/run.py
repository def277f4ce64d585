#!/usr/bin/env python3
"""OMPL's PRM and RRTConnect on cspace's two reference problems, on this machine.

The reference side of BENCHMARKS.md's "beside OMPL" figures: it converts a scene file to the
problem text of `ompl_reference.cpp`, builds that file with g++ against OMPL's C++ library
(Debian: `apt-get install libompl-dev g++`; OMPL 1.5, the version of the reference figures in
../shared/bench-scenes/) and runs it. Not part of CI: the crates need only Rust.

    python3 benches/ompl/run.py build scenes/seed-relative.toml 5000 --seeds 5
    python3 benches/ompl/run.py prm-first scenes/clutter7.toml --seeds 20
    python3 benches/ompl/run.py rrtc-first scenes/seed-relative.toml --seeds 20
    python3 benches/ompl/run.py rrtc-warm scenes/seed-relative.toml 200 --seeds 3

Each seed runs in a process of its own (OMPL's seed can be set once per process); the last
lines are the median and the minimum of the timed runs. `rrtc-first` times each process's
one (cold) solve; `rrtc-warm N` times N solves in one process after an untimed one and reports
their median per process, as cspace's `rrt_timing` times its runs (warm, in one process).

Run cspace's side in the same sitting (`target/release/examples/build_timing seed 5000 discrete 5`,
`cspace bench plan ...`) so that both see the same machine.
"""
import os
import subprocess
import sys
import tempfile
import tomllib

HERE = os.path.dirname(os.path.abspath(__file__))


def problem_text(scene_path):
    """The plain problem text of ompl_reference.cpp for a cspace scene (discs only)."""
    with open(scene_path, "rb") as f:
        scene = tomllib.load(f)
    arm = scene["arm"]
    links = arm["links"]
    relative = arm.get("angles", "absolute") == "relative"
    discs = []
    for i, ob in enumerate(scene.get("obstacles", [])):
        if "circle" not in ob:
            sys.exit(f"{scene_path}: obstacles[{i}]: only circle obstacles are supported here")
        c = ob["circle"]
        discs.append((c["center"][0], c["center"][1], c["radius"]))
    query = scene.get("query")
    if not query or "start" not in query or "goal" not in query:
        sys.exit(f"{scene_path}: query: a start and a goal configuration are needed")
    if isinstance(query["goal"], dict):
        sys.exit(f"{scene_path}: query.goal: a configuration is needed, not a point")
    words = [*arm.get("base", [0.0, 0.0]), len(links), *links, int(relative), len(discs)]
    for d in discs:
        words += list(d)
    words += list(query["start"]) + list(query["goal"])
    return " ".join(repr(float(w)) if isinstance(w, float) else str(w) for w in words) + "\n"


def build(binary):
    source = os.path.join(HERE, "ompl_reference.cpp")
    if os.path.exists(binary) and os.path.getmtime(binary) >= os.path.getmtime(source):
        return
    flags = subprocess.run(["pkg-config", "--cflags", "ompl"], check=True, capture_output=True,
                           text=True).stdout.split()
    subprocess.run(["g++", "-O2", "-o", binary, source, *flags, "-lompl", "-lpthread"], check=True)


def main():
    if len(sys.argv) < 4:
        sys.exit(__doc__)
    mode, scene, *rest = sys.argv[1:]
    seeds = 5
    if "--seeds" in rest:
        i = rest.index("--seeds")
        seeds = int(rest[i + 1])
        del rest[i:i + 2]
    binary = os.path.join(tempfile.gettempdir(), "cspace-ompl-reference")
    build(binary)
    with tempfile.NamedTemporaryFile("w", suffix=".txt", delete=False) as f:
        f.write(problem_text(scene))
    times = []
    try:
        for seed in range(seeds):
            out = subprocess.run([binary, f.name, mode, *rest, str(seed)], check=True,
                                 capture_output=True, text=True).stdout
            sys.stdout.write(out)
            times.append(float(out.split(": ")[1].split(" ms")[0]))
    finally:
        os.unlink(f.name)
    times.sort()
    print(f"{mode} {os.path.basename(scene)} {' '.join(rest)}: median {times[len(times) // 2]:.3f} ms, "
          f"min {times[0]:.3f} ms over {len(times)} seeds")


if __name__ == "__main__":
    main()
