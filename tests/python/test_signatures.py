"""Each signature is written three times (the extension's `#[pyo3(signature)]`, the package's
wrapper with its docstring, the stub `_pbi.pyi`), as PyO3 generates neither a wrapper nor a
stub: this holds the three to the same parameters, kinds and defaults, so that none drifts."""

import ast
import inspect
from pathlib import Path

import pytest

import pbi
from pbi import _pbi

STUB = ast.parse((Path(pbi.__file__).parent / "_pbi.pyi").read_text())


def stub_parameters(node: ast.FunctionDef) -> list:
    """(name, kind, default source) of a stub's function, `self` left out."""
    a = node.args
    out = []
    positional = a.posonlyargs + a.args
    defaults = [None] * (len(positional) - len(a.defaults)) + list(a.defaults)
    for arg, d in zip(positional, defaults):
        if arg.arg != "self":
            out.append((arg.arg, "POSITIONAL_OR_KEYWORD", None if d is None else ast.unparse(d)))
    if a.vararg:
        out.append((a.vararg.arg, "VAR_POSITIONAL", None))
    for arg, d in zip(a.kwonlyargs, a.kw_defaults):
        out.append((arg.arg, "KEYWORD_ONLY", None if d is None else ast.unparse(d)))
    if a.kwarg:
        out.append((a.kwarg.arg, "VAR_KEYWORD", None))
    return out


def runtime_parameters(signature: inspect.Signature) -> list:
    out = []
    for p in signature.parameters.values():
        if p.name == "self":
            continue
        kind = "POSITIONAL_OR_KEYWORD" if p.kind == p.POSITIONAL_ONLY else p.kind.name
        default = None if p.default is p.empty else repr(p.default)
        out.append((p.name, kind, default))
    return out


def stubs(parent=STUB):
    return {n.name: n for n in parent.body if isinstance(n, ast.FunctionDef)}


def same(a: list, b: list) -> bool:
    """The same names and kinds, and the same defaults where both are literals (the extension
    writes a tuple default as `...`)."""
    if [(n, k) for n, k, _ in a] != [(n, k) for n, k, _ in b]:
        return False
    return all(x == y or "Ellipsis" in (x, y) or "..." in (x, y) for (_, _, x), (_, _, y) in zip(a, b))


FUNCTIONS = sorted(n for n, node in stubs().items() if not n.startswith("_") and hasattr(_pbi, n))


@pytest.mark.parametrize("name", FUNCTIONS)
def test_a_function_has_one_signature(name):
    extension = runtime_parameters(inspect.signature(getattr(_pbi, name)))
    stub = stub_parameters(stubs()[name])
    assert same(extension, stub), (extension, stub)
    if name in pbi.__all__:
        wrapper = runtime_parameters(inspect.signature(getattr(pbi, name)))
        assert same(wrapper, extension), (wrapper, extension)


CLASSES = [n for n in STUB.body if isinstance(n, ast.ClassDef)]


@pytest.mark.parametrize("cls", CLASSES, ids=lambda c: c.name)
def test_a_method_has_one_signature(cls):
    for name, node in stubs(cls).items():
        if name.startswith("__"):
            continue  # a slot's signature is CPython's, not the extension's
        method = getattr(getattr(_pbi, cls.name), name)
        if isinstance(method, property) or getattr(method, "__text_signature__", None) is None:
            continue
        assert same(runtime_parameters(inspect.signature(method)), stub_parameters(node)), f"{cls.name}.{name}"


def test_every_function_of_the_extension_has_a_stub():
    public = {n for n in dir(_pbi) if not n.startswith("_") and callable(getattr(_pbi, n)) and not isinstance(getattr(_pbi, n), type)}
    assert public <= set(stubs()), public - set(stubs())
