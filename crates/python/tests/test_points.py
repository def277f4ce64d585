"""Point sets as obstacles from Python: `Scene.with_points` and scenes with a laser scan."""

import numpy as np
import pytest

import cspace
from conftest import ROOT


def test_with_points_adds_one_obstacle_and_leaves_the_scene_alone():
    empty = cspace.Scene.from_toml(
        '[arm]\nbase = [0.5, 0.5]\nlinks = [0.25, 0.25]\nangles = "absolute"\n'
    )
    wall = np.stack([np.full(200, 0.8), np.linspace(0.0, 1.0, 200)], axis=1)
    scene = empty.with_points(wall, 0.01)
    # Straight along +x the arm reaches x = 1.0: through the wall at x = 0.8.
    assert not empty.checker("exact").collides([0.0, 0.0])
    assert scene.checker("exact").collides([0.0, 0.0])
    assert not scene.checker("exact").collides([np.pi / 2, np.pi / 2])
    assert "obstacles=1" in repr(scene) and "obstacles=0" in repr(empty)
    seed = empty
    # Every back end sees it, and float32 / Fortran-ordered input gives the same verdicts.
    q = scene.sample(2000, seed=3)
    want = scene.checker("exact").collides_many(q)
    assert np.array_equal(scene.checker("parry").collides_many(q), want)
    tree = scene.checker("tree").collides_many(q)
    assert np.all(tree[want]), "the tree never misses a contact"
    f32 = seed.with_points(np.asfortranarray(wall.astype(np.float32)), 0.01)
    # float32 rounds the points by up to 3e-8 m: a handful of grazing configurations may flip.
    assert np.mean(f32.checker("exact").collides_many(q) != want) < 0.01


def test_with_points_refuses_bad_arrays():
    seed = cspace.Scene.seed()
    with pytest.raises(ValueError, match="shape"):
        seed.with_points(np.zeros((3, 3)), 0.0)
    with pytest.raises(ValueError, match=r"points\[1\]"):
        seed.with_points(np.array([[0.0, 0.0], [np.nan, 1.0]]), 0.0)
    with pytest.raises(ValueError, match="radius"):
        seed.with_points(np.zeros((2, 2)), -1.0)


def test_the_scan_scene_maps_and_plans():
    scene = cspace.Scene.load(ROOT / "scenes" / "scan-room.toml")
    grid = scene.cspace_map(resolution=128)
    assert 0.5 < (grid == 255).mean() < 0.95
    plan = scene.plan(samples=500, seed=1)
    chk = scene.checker("exact")
    assert not chk.collides_many(plan.configs).any()
