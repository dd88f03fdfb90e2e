"""The package's surface: docstrings, stubs, the build layout."""

import ast
import inspect
import pathlib

import posegeo

PKG = pathlib.Path(posegeo.__file__).parent


def test_every_public_name_has_a_docstring():
    for name in posegeo.__all__:
        obj = getattr(posegeo, name)
        if name in ("__version__", "metrics"):
            continue
        assert obj.__doc__ and obj.__doc__.strip(), name
        if inspect.isclass(obj):
            for attr, member in vars(obj).items():
                if attr.startswith("_"):
                    continue
                assert getattr(member, "__doc__", None), f"{name}.{attr}"


def test_stubs_cover_the_module():
    stub = PKG / "_posegeo.pyi"
    assert stub.is_file() and (PKG / "py.typed").is_file()
    tree = ast.parse(stub.read_text())
    defined = set()
    for node in tree.body:
        if isinstance(node, (ast.FunctionDef, ast.ClassDef)):
            defined.add(node.name)
        elif isinstance(node, ast.AnnAssign):
            defined.add(node.target.id)
    missing = set(posegeo.__all__) - defined
    assert not missing, missing
    # And nothing public in the compiled module is left out of __all__.
    from posegeo import _posegeo

    public = {n for n in dir(_posegeo) if not n.startswith("_")}
    assert public <= set(posegeo.__all__), public - set(posegeo.__all__)


def test_stub_methods_exist():
    tree = ast.parse((PKG / "_posegeo.pyi").read_text())
    for node in tree.body:
        if isinstance(node, ast.ClassDef) and hasattr(posegeo, node.name):
            cls = getattr(posegeo, node.name)
            for item in node.body:
                if isinstance(item, ast.AnnAssign) and issubclass(cls, BaseException):
                    assert hasattr(cls("m", "f", 1), item.target.id)  # instance attributes
                elif isinstance(item, (ast.FunctionDef, ast.AnnAssign)):
                    name = item.name if isinstance(item, ast.FunctionDef) else item.target.id
                    assert hasattr(cls, name), f"{node.name}.{name}"
        elif isinstance(node, ast.FunctionDef):
            assert callable(getattr(posegeo, node.name)), node.name


def test_version_and_help():
    assert posegeo.__version__.count(".") == 2
    text = inspect.getdoc(posegeo.pairwise)
    assert "thetas" in text and "geodesic-approx" in text
    assert "FILE:LINE" in posegeo.FormatError.__doc__
