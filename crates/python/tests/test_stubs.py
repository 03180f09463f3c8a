"""The stubs (boustro/__init__.pyi) describe the module as it is: the same names, the
same parameters and defaults, the same docstrings; everything public has a docstring."""

from __future__ import annotations

import ast
import inspect
from pathlib import Path

import boustro

STUB = Path(__file__).resolve().parents[1] / "python/boustro/__init__.pyi"


def stub_tree():
    return ast.parse(STUB.read_text())


def runtime(name):
    obj = boustro
    for part in name.split("."):
        obj = getattr(obj, part)
    return obj


def stub_items():
    """(qualified name, ast node) of every def and class in the stub."""
    for node in stub_tree().body:
        if isinstance(node, (ast.FunctionDef, ast.ClassDef)):
            yield node.name, node
        if isinstance(node, ast.ClassDef):
            for sub in node.body:
                if isinstance(sub, ast.FunctionDef):
                    yield f"{node.name}.{sub.name}", sub


def test_the_stubs_name_what_the_module_exports():
    tree = stub_tree()
    names = {n.name for n in tree.body if isinstance(n, (ast.FunctionDef, ast.ClassDef))}
    names |= {t.id for n in tree.body if isinstance(n, ast.AnnAssign) for t in [n.target]}
    exported = set(boustro.__all__)
    assert exported - names == set()
    assert names - exported == set()
    assert (STUB.parent / "py.typed").is_file()


def test_docstrings_are_the_modules():
    checked = 0
    for name, node in stub_items():
        if name.split(".")[-1].startswith("__"):
            continue
        want = inspect.cleandoc(runtime(name).__doc__ or "")
        assert want, f"{name} has no docstring"
        assert ast.get_docstring(node) == want, name
        checked += 1
    assert checked > 50


def test_parameters_and_defaults_are_the_modules():
    for name, node in stub_items():
        if not isinstance(node, ast.FunctionDef) or any(
            isinstance(d, ast.Name) and d.id == "property" for d in node.decorator_list
        ) or name.split(".")[-1].startswith("__"):
            continue
        sig = inspect.signature(runtime(name))
        a = node.args
        params = [p.arg for p in a.posonlyargs + a.args + a.kwonlyargs if p.arg != "self"]
        assert params == [p for p in sig.parameters if p != "self"], name
        defaults = dict(zip([p.arg for p in a.args][::-1], a.defaults[::-1]))
        defaults.update({p.arg: d for p, d in zip(a.kwonlyargs, a.kw_defaults) if d is not None})
        for p in sig.parameters.values():
            if p.default is inspect.Parameter.empty:
                assert p.name not in defaults, (name, p.name)
            else:
                assert ast.literal_eval(defaults[p.name]) == p.default, (name, p.name)
            kind = "kw" if p.kind is inspect.Parameter.KEYWORD_ONLY else "pos"
            assert (p.name in [k.arg for k in a.kwonlyargs]) == (kind == "kw"), (name, p.name)


def test_every_public_runtime_attribute_is_documented():
    for cls in (boustro.Map, boustro.Plan, boustro.Route, boustro.Validation):
        assert cls.__doc__
        for attr, value in vars(cls).items():
            if attr.startswith("_"):
                continue
            assert getattr(value, "__doc__", None), f"{cls.__name__}.{attr}"
    for f in (boustro.scale_out.plan_file, boustro.scale_out.plan_files, boustro.scale_out.plan_folder):
        assert f.__doc__
    assert boustro.__doc__ and boustro.scale_out.__doc__


import boustro.scale_out  # noqa: E402  (the submodule, for the last test)
