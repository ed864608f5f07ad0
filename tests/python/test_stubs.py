"""The typed stubs describe the compiled module, and the public API has its docstrings."""

import ast
import pathlib

import quadsmc
from quadsmc import _quadsmc

STUB = pathlib.Path(quadsmc.__file__).with_name("_quadsmc.pyi")


def stub_names():
    tree = ast.parse(STUB.read_text())
    top = {n.name for n in tree.body if isinstance(n, (ast.ClassDef, ast.FunctionDef))}
    members = {}
    for n in tree.body:
        if isinstance(n, ast.ClassDef):
            members[n.name] = {m.name for m in n.body if isinstance(m, ast.FunctionDef)}
    return top, members


def test_every_compiled_name_is_in_the_stub_and_back():
    top, members = stub_names()
    compiled = {n for n in dir(_quadsmc) if not n.startswith("__")}
    assert compiled == top
    for cls, names in members.items():
        public = {n for n in dir(getattr(_quadsmc, cls)) if not n.startswith("_")}
        names = names - {"__init__"}
        if cls == "ScenarioError":
            continue  # attributes, declared as annotations
        assert names == public - set(dir(object)) - {"with_traceback", "args"}, cls


def test_the_public_api_has_docstrings():
    for name in quadsmc.__all__:
        assert getattr(quadsmc, name).__doc__, name
    for method in ("load", "from_text", "set", "update", "check"):
        assert getattr(quadsmc.Scenario, method).__doc__, method
