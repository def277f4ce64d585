"""The package's surface: stubs match the module, everything public has a docstring."""

import ast
import pydoc
from pathlib import Path

import numpy as np

import cspace

STUB = Path(cspace.__file__).with_name("__init__.pyi")


def _stub_classes():
    tree = ast.parse(STUB.read_text())
    out = {}
    for node in tree.body:
        if isinstance(node, ast.ClassDef):
            out[node.name] = {
                n.name for n in node.body if isinstance(n, ast.FunctionDef)
            }
    return out


def test_package_ships_stubs_and_py_typed():
    assert STUB.exists()
    assert STUB.with_name("py.typed").exists()


def test_stubs_match_the_module():
    classes = _stub_classes()
    for name in ["Scene", "Checker", "Plan", "SceneError", "PlanError"]:
        assert name in classes, name
        runtime = getattr(cspace, name)
        public = {m for m in dir(runtime) if not m.startswith("_")}
        if issubclass(runtime, Exception):
            continue
        stubbed = {m for m in classes[name] if not m.startswith("_")}
        assert stubbed == public, (name, stubbed ^ public)
    assert set(cspace.__all__) >= {"Scene", "Checker", "Plan", "SceneError", "PlanError"}


def _stub_signatures():
    """{class: {method: (kind, [(parameter, default source or None)])}} from the stub."""
    out = {}
    for node in ast.parse(STUB.read_text()).body:
        if not isinstance(node, ast.ClassDef):
            continue
        methods = {}
        for f in node.body:
            if not isinstance(f, ast.FunctionDef):
                continue
            decorators = {ast.unparse(d) for d in f.decorator_list}
            kind = "property" if "property" in decorators else (
                "static" if "staticmethod" in decorators else "method")
            args = f.args.posonlyargs + f.args.args
            defaults = [None] * (len(args) - len(f.args.defaults)) + [
                ast.unparse(d) for d in f.args.defaults]
            params = [(a.arg, d) for a, d in zip(args, defaults) if a.arg != "self"]
            methods[f.name] = (kind, params)
        out[node.name] = methods
    return out


def test_stub_signatures_match_the_module():
    """Every stubbed method has the runtime's parameters, in order, with its defaults; every
    stubbed property is a property at runtime, every static method static."""
    import inspect

    for cls_name, methods in _stub_signatures().items():
        runtime = getattr(cspace, cls_name)
        if issubclass(runtime, Exception):
            continue
        for name, (kind, params) in methods.items():
            if name.startswith("__"):
                continue
            attr = inspect.getattr_static(runtime, name)
            where = f"{cls_name}.{name}"
            if kind == "property":
                assert inspect.isdatadescriptor(attr), where
                continue
            assert isinstance(attr, staticmethod) == (kind == "static"), where
            sig = inspect.signature(getattr(runtime, name))
            got = [
                (p.name, None if p.default is inspect.Parameter.empty else repr(p.default))
                for p in sig.parameters.values()
                if p.name != "self"
            ]
            want = [(n, None if d is None else repr(ast.literal_eval(d))) for n, d in params]
            assert got == want, where


def test_everything_public_is_documented():
    for cls in [cspace.Scene, cspace.Checker, cspace.Plan, cspace.SceneError, cspace.PlanError]:
        assert cls.__doc__ and len(cls.__doc__) > 40, cls
        assert cls.__module__ == "cspace"
        for name in dir(cls):
            if not name.startswith("_") and not issubclass(cls, Exception):
                assert getattr(cls, name).__doc__, f"{cls.__name__}.{name}"
    text = pydoc.render_doc(cspace.Scene, renderer=pydoc.plaintext)
    for word in ["load", "checker", "cspace_map", "task_map", "plan", "SceneError"]:
        assert word in text


def test_class_docstring_examples_run():
    import doctest

    for cls in [cspace.Scene]:
        examples = doctest.DocTestParser().get_doctest(
            cls.__doc__, {"cspace": cspace}, cls.__name__, None, 0)
        assert len(examples.examples) >= 5
        runner = doctest.DocTestRunner(optionflags=doctest.NORMALIZE_WHITESPACE)
        runner.run(examples)
        assert runner.failures == 0


def test_scene_constructor_takes_an_arm():
    import pytest

    with pytest.raises(TypeError, match="links"):
        cspace.Scene()
    # A path is not an arm: Scene.load reads files.
    with pytest.raises(ValueError, match="links"):
        cspace.Scene("scenes/seed.toml", (0, 0))


def test_properties_and_reprs():
    s = cspace.Scene.seed()
    assert (s.name, s.dof, s.convention, s.obstacle_count) == ("seed", 2, "absolute", 3)
    np.testing.assert_array_equal(s.start, [np.pi / 2, np.pi / 2])
    np.testing.assert_array_equal(s.goal, [np.pi, np.pi])
    assert s.goal_point is None and s.limits == [None, None]
    np.testing.assert_array_equal(s.links, [0.25, 0.25])
    assert s.base == (0.5, 0.5) and s.workspace == ((0.0, 0.0), (1.0, 1.0))
    pts = s.joint_positions(s.start)
    assert pts.shape == (3, 2)
    np.testing.assert_allclose(pts[-1], [0.5, 1.0], atol=1e-12)
    assert cspace.Scene.from_toml(s.to_toml()).fingerprint == s.fingerprint
    assert "seed" in repr(s)
    chk = s.checker("tree")
    assert chk.depth == cspace.DEFAULT_DEPTH and chk.backend == "tree" and chk.dof == 2
    assert s.checker("exact").depth is None
    assert [(s.checker(b).verdicts, s.checker(b).clearances) for b in cspace.BACKENDS] == [
        ("conservative", "none"), ("exact", "exact"), ("exact", "exact")]
    assert "tree" in repr(chk)
    Q = s.sample(4, seed=9)
    assert Q.shape == (4, 2) and Q.dtype == np.float64
    np.testing.assert_array_equal(Q, s.sample(4, seed=9))
    assert not np.array_equal(Q, s.sample(4, seed=10))
    p = s.plan(samples=200)
    assert "prm" in repr(p) and p.to_dict()["length"] == p.length
    assert '"configs"' in p.to_json()


def test_json_scenes_load_like_toml(tmp_path):
    tomllib = __import__("pytest").importorskip("tomllib")
    import json

    from conftest import ROOT

    for name in ["seed.toml", "polygons.toml", "three-link.toml"]:
        toml_path = ROOT / "scenes" / name
        data = tomllib.loads(toml_path.read_text())
        json_path = tmp_path / (toml_path.stem + ".json")
        json_path.write_text(json.dumps(data))
        a, b = cspace.Scene.load(toml_path), cspace.Scene.load(json_path)
        assert a.fingerprint == b.fingerprint and a.name == b.name
        np.testing.assert_array_equal(
            a.cspace_map(resolution=32), b.cspace_map(resolution=32)
        )
        assert cspace.Scene.from_json(json_path.read_text()).fingerprint == a.fingerprint
