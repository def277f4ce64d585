"""Shared fixtures: the repository's scenes and the `cspace` command-line binary.

The suite compares the module with the CLI built from the same crates. The binary is
`$CSPACE_CLI` when set, else `cspace` under `$CARGO_TARGET_DIR/release` or the workspace's
`target/release`; when none exists it is built once with `cargo build --release --bin cspace`.
"""

import json
import os
import subprocess
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[3]
SCENES = sorted(p for p in (ROOT / "scenes").iterdir() if p.suffix in (".toml", ".json"))
# `data/` holds the scan and point files some bad scenes refer to.
BAD_SCENES = sorted(p for p in (ROOT / "tests" / "bad-scenes").iterdir() if p.is_file())


def _cli_path() -> Path:
    if os.environ.get("CSPACE_CLI"):
        return Path(os.environ["CSPACE_CLI"])
    target = Path(os.environ.get("CARGO_TARGET_DIR", ROOT / "target"))
    return target / "release" / "cspace"


@pytest.fixture(scope="session")
def cli() -> Path:
    path = _cli_path()
    if not path.exists():
        subprocess.run(
            ["cargo", "build", "--release", "--bin", "cspace"], cwd=ROOT, check=True
        )
    assert path.exists(), f"no cspace binary at {path}"
    return path


def run_cli(cli: Path, *args: str, check: bool = True) -> subprocess.CompletedProcess:
    """Runs the CLI from the repository root; returns the completed process (text)."""
    proc = subprocess.run(
        [str(cli), *map(str, args)], cwd=ROOT, capture_output=True, text=True
    )
    if check and proc.returncode != 0:
        raise AssertionError(
            f"cspace {' '.join(map(str, args))} exited {proc.returncode}: {proc.stderr}"
        )
    return proc


def cli_json(cli: Path, *args: str) -> dict:
    return json.loads(run_cli(cli, *args).stdout)


def read_pgm(path: Path):
    """A binary PGM (P5, maxval 255) as a uint8 array."""
    import numpy as np

    data = path.read_bytes()
    parts = data.split(maxsplit=4)
    assert parts[0] == b"P5", f"{path}: not a binary PGM"
    width, height, maxval = int(parts[1]), int(parts[2]), int(parts[3])
    assert maxval == 255
    # The header ends with one whitespace byte after maxval; the pixels are the rest.
    pixels = np.frombuffer(data[len(data) - width * height :], dtype=np.uint8)
    return pixels.reshape(height, width)
