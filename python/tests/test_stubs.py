"""The type stubs name every class, method and function of the extension
module, and every public call has a docstring."""

from __future__ import annotations

import ast
import inspect
import subprocess
import sys
from pathlib import Path

import pytest

import shoal
from shoal import _shoal

STUB = Path(shoal.__file__).with_name("_shoal.pyi")


def stubbed():
    tree = ast.parse(STUB.read_text())
    names = {}
    for node in tree.body:
        if isinstance(node, ast.ClassDef):
            names[node.name] = {n.name for n in node.body if isinstance(n, (ast.FunctionDef, ast.AsyncFunctionDef))}
        elif isinstance(node, ast.FunctionDef):
            names[node.name] = None
    return names


def public(cls):
    return {n for n in vars(cls) if not n.startswith("_") or n in ("__arrow_c_stream__", "__arrow_c_schema__")}


def test_every_class_and_method_is_in_the_stubs():
    stubs = stubbed()
    for name, obj in vars(_shoal).items():
        if name.startswith("__"):
            continue
        assert name in stubs, name
        if inspect.isclass(obj):
            missing = public(obj) - stubs[name]
            assert not missing, (name, missing)


def test_every_public_call_is_documented():
    for name in shoal.__all__:
        obj = getattr(shoal, name)
        if name.startswith("_") or not callable(obj):
            continue
        assert (obj.__doc__ or "").strip(), name
        if inspect.isclass(obj) and obj.__module__ == "shoal":
            for m in public(obj):
                assert (getattr(obj, m).__doc__ or "").strip(), f"{name}.{m}"


def test_the_stubs_type_check_the_examples():
    pytest.importorskip("mypy")
    root = Path(__file__).resolve().parents[2]
    p = subprocess.run(
        [sys.executable, "-m", "mypy", "--ignore-missing-imports", "--follow-imports=silent",
         str(root / "examples" / "python"), str(root / "python" / "shoal")],
        capture_output=True, text=True)
    assert p.returncode == 0, p.stdout + p.stderr
