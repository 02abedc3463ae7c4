"""The package's surface: docstrings everywhere, stubs that match the module."""

import ast
import inspect
import pathlib

import raggio
from raggio import _raggio


def test_every_public_function_and_method_has_a_docstring():
    missing = []
    for name in raggio.__all__:
        obj = getattr(raggio, name)
        if callable(obj) and not (obj.__doc__ or "").strip():
            missing.append(name)
        if inspect.isclass(obj):
            for attr, member in vars(obj).items():
                if attr.startswith("__") or not (callable(member) or isinstance(member, property)
                                                 or type(member).__name__ == "getset_descriptor"):
                    continue
                if not (getattr(member, "__doc__", None) or "").strip():
                    missing.append(f"{name}.{attr}")
    assert not missing, missing


def test_stubs_ship_and_match_the_extension():
    pkg = pathlib.Path(raggio.__file__).parent
    assert (pkg / "py.typed").exists()
    stub = ast.parse((pkg / "_raggio.pyi").read_text())
    stubbed = {n.name: n for n in stub.body if isinstance(n, (ast.FunctionDef, ast.ClassDef))}
    for name in ("load_file", "load_string", "load_dict", "render", "write_image", "encode_png"):
        fn = stubbed[name]
        want = [a.arg for a in fn.args.args + fn.args.kwonlyargs]
        got = list(inspect.signature(getattr(_raggio, name)).parameters)
        assert got == want, name
    scene_members = {n.name for n in stubbed["Scene"].body if isinstance(n, ast.FunctionDef)}
    for attr in vars(raggio.Scene):
        if not attr.startswith("__"):
            assert attr in scene_members, attr
