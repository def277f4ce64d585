"""Scenes from Python values: the constructor validates as the file loader does (the same
messages, naming the argument), the edits return new scenes, the obstacles come back as
arrays, and every scene round-trips through `to_toml` and pickle."""

import copy
import math
import pickle

import numpy as np
import pytest

import cspace

from conftest import ROOT, SCENES

SEED_CIRCLES = np.array([[0.1913, 0.6968, 0.0940], [0.8095, 0.5058, 0.1010], [0.6095, 0.2058, 0.0840]])


def seed_like(**kw):
    args = dict(links=[0.25, 0.25], base=(0.5, 0.5), circles=SEED_CIRCLES, convention="absolute",
                start=[np.pi / 2, np.pi / 2], goal=[np.pi, np.pi], name="seed")
    args.update(kw)
    return cspace.Scene(**args)


def test_the_seed_scene_from_values_is_the_seed_scene():
    seed = cspace.Scene.seed()
    made = cspace.Scene(seed.links, seed.base, convention=seed.convention, name="seed",
                        start=seed.start, goal=seed.goal, **seed.obstacles())
    assert made == seed and made.fingerprint == seed.fingerprint
    assert made.origin == "Scene()"
    np.testing.assert_array_equal(made.cspace_map(resolution=64), seed.cspace_map(resolution=64))


def test_defaults_are_the_file_defaults():
    s = cspace.Scene([1.0], (0, 0))
    assert (s.name, s.dof, s.convention, s.self_collision) == ("scene", 1, "relative", False)
    assert s.workspace == ((0.0, 0.0), (1.0, 1.0)) and s.start is None and s.obstacle_count == 0
    assert s.limits == [None]
    text = "[arm]\nbase = [0.0, 0.0]\nlinks = [1.0]\n"
    assert cspace.Scene.from_toml(text, origin="scene.toml") == s


@pytest.mark.parametrize("path", SCENES, ids=lambda p: p.name)
def test_every_scene_round_trips(path):
    s = cspace.Scene.load(path)
    again = cspace.Scene.from_toml(s.to_toml(), origin=str(path))
    assert again == s and again.fingerprint == s.fingerprint
    copies = (pickle.loads(pickle.dumps(s)), copy.copy(s), copy.deepcopy(s))
    if s.to_toml().count("scan =") or s.to_toml().count("points ="):
        # A point set travels as its points (the data, not the file), in the order its point
        # tree keeps them: the copies are the same obstacles, checked by their verdicts.
        Q = s.sample(2000, seed=3)
        want = s.checker("exact").collides_many(Q)
        for other in copies:
            assert other.obstacle_count == s.obstacle_count
            assert (other.checker("exact").collides_many(Q) == want).all()
        return
    for other in copies:
        assert other == s and other.origin == s.origin and other.fingerprint == s.fingerprint
        assert other.to_toml() == s.to_toml()


def test_constructed_scenes_round_trip_through_toml():
    s = cspace.Scene([0.3, 0.2, 0.1], [0.1, -0.2], circles=[[0.4, 0.1, 0.05]],
                     polygons=[np.array([[0.0, 0.3], [0.2, 0.3], [0.1, 0.5]])], link_radius=0.01,
                     limits=[(-3, 3), (-2, 2), (-1, 1)], self_collision=True,
                     workspace=((-1, -1), (1, 1)), start=[0, 0, 0], goal_point=[0.3, 0.2], name="x")
    again = cspace.Scene.from_toml(s.to_toml())
    assert again == s
    assert again.limits == [(-3.0, 3.0), (-2.0, 2.0), (-1.0, 1.0)]
    assert again.goal_point == (0.3, 0.2) and again.workspace == ((-1.0, -1.0), (1.0, 1.0))
    obs = again.obstacles()
    np.testing.assert_array_equal(obs["circles"], [[0.4, 0.1, 0.05]])
    assert len(obs["polygons"]) == 1 and obs["polygons"][0].shape == (3, 2)


def test_occupancy_scenes_carry_their_map(tmp_path):
    import shutil

    for name in ["occupancy.toml", "lab.yaml", "lab.pgm"]:
        shutil.copy(ROOT / "scenes" / name, tmp_path / name)
    s = cspace.Scene.load(tmp_path / "occupancy.toml")
    data = pickle.dumps(s)
    # A worker that cannot read the files still gets the same obstacles.
    shutil.rmtree(tmp_path)
    again = pickle.loads(data)
    assert again == s and again.fingerprint == s.fingerprint
    assert again.to_toml() == s.to_toml() and "occupancy" in again.to_toml()
    Q = s.sample(500, seed=2)
    np.testing.assert_array_equal(again.checker().collides_many(Q), s.checker().collides_many(Q))


# Each rule of the scene loader, broken through the constructor's arguments: the message is the
# loader's, the field the argument.
BAD = [
    (dict(links=[0.25, -0.2]), r"^Scene\(\): links\[1\]: link length -0\.2 is not allowed"),
    (dict(links=[]), r"^Scene\(\): links: an arm needs at least one link"),
    (dict(links=[0.1] * 65), r"links: an arm may have at most 64 links"),
    (dict(links=[math.inf, 0.2]), r"links\[0\]: link length inf"),
    (dict(base=(0.5,)), r"base: \[0\.5\] is not a point"),
    (dict(base=(0.5, math.nan)), r"base: coordinate NaN"),
    (dict(link_radius=-0.1), r"link_radius: link radius -0\.1"),
    (dict(circles=[[0.1, 0.2, -0.3]]), r"circles\[0\]: circle radius -0\.3"),
    (dict(circles=[[0.1, 0.2, 0.3], [2e6, 0.2, 0.1]]), r"circles\[1\]: coordinate 2000000\.0"),
    (dict(polygons=[[[0, 0], [1, 0]]]), r"polygons\[0\]: a polygon needs at least 3 vertices"),
    (dict(polygons=[[[0, 0], [1, 0], [1, 1]], [[0, 0], [1, 1], [1, 0], [0, 1]]]),
     r"polygons\[1\]: edges .* touch or cross"),
    (dict(polygons=[[[0, 0], [1, 0], [0, 0]]]), r"polygons\[0\]: vertices 0 and 2 are the same"),
    (dict(polygons=[[[0, 0], [1, 0], [2, 0]]]), r"polygons\[0\]: the polygon has zero area"),
    (dict(limits=[(0, 1)]), r"limits: 1 limits given for an arm of 2 joints"),
    (dict(limits=[(1, 0), (0, 1)]), r"limits\[0\]: "),
    (dict(workspace=((1, 0), (0, 1))), r"workspace: workspace max \[0\.0, 1\.0\] must be above"),
    (dict(start=[0.1], goal=[0, 0]), r"start: \[0\.1\] has 1 angles, the arm has 2 joints"),
    (dict(start=[0, 0], goal=[0, math.nan]), r"goal\[1\]: angle NaN is not allowed"),
    (dict(start=[0, 0], goal_point=(5.0, 5.0)), r"goal_point: point \[5\.0, 5\.0\] is out of reach"),
    (dict(start=[0, 0], goal=[0, 0], goal_point=(0.6, 0.6)), r"goal, goal_point: gives both"),
    (dict(start=[0, 0]), r"goal: missing"),
    (dict(goal=[0, 0]), r"start: missing"),
    (dict(limits=[(-1, 1), (-1, 1)], start=[2, 0], goal=[0, 0]),
     r"start\[0\]: angle 2\.0 is outside joint 0's limits"),
]


@pytest.mark.parametrize("kwargs, needle", BAD, ids=[b[1][:40] for b in BAD])
def test_constructor_errors_are_the_loaders(kwargs, needle):
    args = dict(links=[0.25, 0.25], base=(0.5, 0.5))
    args.update(kwargs)
    with pytest.raises(cspace.SceneError, match=needle):
        cspace.Scene(**args)


def test_constructor_messages_equal_the_files():
    # The same rule broken in a file and through arguments: the same text after the field.
    text = "[arm]\nbase = [0.5, 0.5]\nlinks = [0.25, 0.25]\n[[obstacles]]\ncircle = { center = [0.1, 0.2], radius = -0.3 }\n"
    with pytest.raises(cspace.SceneError) as from_file:
        cspace.Scene.from_toml(text, origin="f.toml")
    with pytest.raises(cspace.SceneError) as from_args:
        cspace.Scene([0.25, 0.25], (0.5, 0.5), circles=[[0.1, 0.2, -0.3]])
    assert str(from_file.value).split(": ", 2)[2] == str(from_args.value).split(": ", 2)[2]


@pytest.mark.parametrize(
    "kwargs, needle",
    [
        (dict(circles=np.zeros((2, 2))), r"circles: expected an \(N, 3\) array"),
        (dict(circles="abc"), "circles"),
        (dict(polygons=np.zeros((3, 2))), r"polygons\[0\]: expected an \(N, 2\) array"),
        (dict(polygons=5), "polygons"),
        (dict(links="ab"), "links"),
        (dict(convention="sideways"), "convention"),
        (dict(workspace=(0, 1)), "workspace"),
        (dict(limits=[(0, 1), None]), "limits"),
        (dict(link_radius="thin"), "link_radius"),
    ],
)
def test_argument_shapes_are_named(kwargs, needle):
    args = dict(links=[0.25, 0.25], base=(0.5, 0.5))
    args.update(kwargs)
    with pytest.raises(ValueError, match=needle):
        cspace.Scene(**args)


def test_edits_return_new_scenes():
    seed = cspace.Scene.seed()
    more = seed.with_obstacles(circles=[[0.5, 0.9, 0.05]], polygons=[[[0.0, 0.0], [0.1, 0.0], [0.0, 0.1]]])
    assert (seed.obstacle_count, more.obstacle_count) == (3, 5)
    assert more.obstacles()["circles"].shape == (4, 3) and len(more.obstacles()["polygons"]) == 1
    # The new disc is obstacle 3: the arm pointing up touches it.
    assert (1, 3) in more.checker().contacts([np.pi / 2, np.pi / 2])
    assert seed.checker().contacts([np.pi / 2, np.pi / 2]) == []
    bare = seed.without_obstacles()
    assert bare.obstacle_count == 0 and bare.start is not None
    assert not bare.checker().collides_many(seed.sample(200)).any()
    moved = seed.with_query(goal_point=(0.5, 0.9))
    assert moved.goal is None and moved.goal_point == (0.5, 0.9)
    np.testing.assert_array_equal(moved.start, seed.start)
    again = moved.with_query(start=[0.0, 0.0], goal=[1.0, 1.0])
    assert again.goal_point is None and list(again.goal) == [1.0, 1.0]
    assert seed.goal is not None and seed.goal_point is None  # unchanged
    with pytest.raises(cspace.SceneError, match=r"^seed\.toml: circles\[1\]: circle radius 0\.0"):
        seed.with_obstacles(circles=[[0.5, 0.5, 0.1], [0.5, 0.5, 0.0]])
    with pytest.raises(cspace.SceneError, match=r"polygons\[0\]: a polygon needs"):
        seed.with_obstacles(polygons=[[[0, 0], [1, 1]]])
    with pytest.raises(cspace.SceneError, match=r"goal_point: point .* out of reach"):
        seed.with_query(goal_point=(3.0, 3.0))
