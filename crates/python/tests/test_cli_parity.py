"""The module against the CLI on every scene in scenes/: the same crates must give the same
verdicts, maps and plans."""

import math

import numpy as np
import pytest

import cspace

from conftest import SCENES, cli_json, read_pgm, run_cli

BACKENDS = ["tree", "exact", "parry"]


def _theta_arg(q) -> str:
    # repr() of a Python float round-trips exactly, and the CLI parses it back to the same f64.
    return ",".join(repr(float(a)) for a in q)


@pytest.mark.parametrize("path", SCENES, ids=lambda p: p.name)
def test_verdicts_equal_cspace_check(cli, path):
    scene = cspace.Scene.load(path)
    checkers = {b: scene.checker(b) for b in BACKENDS}
    configs = scene.sample(12, seed=7)
    if scene.start is not None:
        configs = np.vstack([configs, scene.start])
    seen_collision = False
    for q in configs:
        out = cli_json(cli, "check", path, "--theta", _theta_arg(q), "--json")
        np.testing.assert_array_equal(out["theta"], q)
        assert scene.checker("exact").collides(q) == out["collides"]
        seen_collision |= out["collides"]
        for b, chk in checkers.items():
            want = out["backends"][b]
            assert chk.collides(q) == want["collides"], (b, q)
            assert chk.contacts(q) == [
                (c["link"], c["obstacle"]) for c in want["contacts"] if "obstacle" in c
            ], (b, q)
            assert chk.self_contacts(q) == [
                (c["link"], c["other_link"])
                for c in want["contacts"]
                if "other_link" in c and c["link"] < c["other_link"]
            ], (b, q)
            if b == "tree":
                assert "clearance" not in want
                with pytest.raises(ValueError, match="clearance"):
                    chk.clearance(q)
            else:
                assert chk.clearance(q) == want["clearance"], (b, q)
    # The batch call answers what the single calls answer.
    for chk in checkers.values():
        many = chk.collides_many(configs)
        assert many.dtype == np.bool_ and many.shape == (len(configs),)
        assert list(many) == [chk.collides(q) for q in configs]
    assert seen_collision or path.stem in ("wrap", "limits", "seed-relative", "seed"), (
        "the random draws should hit something in a cluttered scene"
    )


@pytest.mark.parametrize("path", SCENES, ids=lambda p: p.name)
def test_maps_equal_cspace_map(cli, path, tmp_path):
    scene = cspace.Scene.load(path)
    for backend in ["exact", "tree"]:
        out = tmp_path / backend
        run_cli(
            cli, "map", path, "--resolution", "96", "--task-resolution", "48",
            "--backend", backend, "--out", out,
        )
        cmap = scene.cspace_map(resolution=96, backend=backend)
        assert cmap.dtype == np.uint8 and cmap.shape == (96, 96)
        np.testing.assert_array_equal(cmap, read_pgm(out / "cspace.pgm"))
        assert set(np.unique(cmap)) <= {0, 255}
        tmap = scene.task_map(resolution=48, backend=backend)
        assert tmap.dtype == np.uint8 and tmap.shape == (48, 48)
        np.testing.assert_array_equal(tmap, read_pgm(out / "taskspace.pgm"))
        assert set(np.unique(tmap)) <= {0, 128, 255}


def test_map_rows_are_theta1():
    # Row i is θ1's index: the seed scene's map is not symmetric, so a transposed map differs.
    scene = cspace.Scene.seed()
    chk = scene.checker("exact")
    cmap = scene.cspace_map(resolution=64)
    assert not np.array_equal(cmap, cmap.T)
    # Cell (i, j) samples θ = (i, j) · 2π/N (the CLI's grid, cell corners at 0).
    hits = 0
    for i, j in [(0, 0), (5, 40), (16, 16), (40, 5), (63, 1), (30, 50)]:
        q = [2 * math.pi * i / 64, 2 * math.pi * j / 64]
        free = cmap[i, j] == 255
        hits += not free
        assert free != chk.collides(q), (i, j)
    assert hits > 0
