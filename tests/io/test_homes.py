"""One home per format: each format's writers and readers in one package, the old module paths giving the same
names; and one home per name: no private name imported from another module anywhere in easement (src/), nor
read through a name imported from one."""

from __future__ import annotations

import ast
import importlib
from pathlib import Path

import pytest

import easement
import easement.io
from easement.alignment.stationing import COINCIDENT
from easement.io.formats import FORMATS

IO = Path(easement.io.__file__).parent
SRC = Path(easement.__file__).parent
#: Private names still read through an imported module (``module._name``), each to be given a public home; no
#: other may appear (the scan below), and one given its home leaves this list.
PRIVATE_READS = {
    "batch.py: construct._check_form", "batch.py: construct._check_method", "batch.py: construct._check_degree",
    "batch.py: construct._check_interior", "kernels/approximate.py: bspline._basis_nonzero",
}


@pytest.mark.parametrize("old, new", [
    ("easement.io.alignment_dxf", "easement.io.dxf.route"),
    ("easement.io.alignment_ifc", "easement.io.ifc.route"),
    ("easement.io.alignment_landxml", "easement.io.landxml.route"),
    ("easement.io.alignment_csv", "easement.io.csv.route"),
    ("easement.io.setting_out", "easement.io.csv.curve"),
])
def test_old_paths_give_the_same_names(old, new):
    alias, module = importlib.import_module(old), importlib.import_module(new)
    assert alias.__all__ == module.__all__ and alias.__all__
    assert all(getattr(alias, name) is getattr(module, name) for name in module.__all__)
    private = [name for name in vars(module) if name.startswith("_") and not name.startswith("__")]
    assert all(getattr(alias, name) is getattr(module, name) for name in private)  # through __getattr__


@pytest.mark.parametrize("package, names", [
    ("dxf", ["write_dxf", "read_dxf", "write_alignment_dxf", "PLAN_LAYERS", "INSUNITS"]),
    ("ifc", ["write_ifc", "read_ifc", "load_ifc", "write_alignment_ifc", "horizontal_segments"]),
    ("landxml", ["write_landxml", "read_landxml", "load_landxml", "write_alignment_landxml",
                 "read_alignment_landxml", "NAMESPACE"]),
    ("csv", ["write_csv", "setting_out_rows", "write_alignment_csv", "alignment_setting_out_rows"]),
])
def test_each_format_has_one_package(package, names):
    module = importlib.import_module(f"easement.io.{package}")
    assert all(callable(getattr(module, n)) or isinstance(getattr(module, n), (dict, str, tuple)) for n in names)
    homes = {f.module.rsplit(".", 1)[0] for f in FORMATS if f.name == package}
    assert homes == {f"easement.io.{package}"}  # the curve's and the route's writers both live there


def test_one_coincidence_for_both_tables():
    from easement.io.csv import curve, route

    assert curve.COINCIDENT is COINCIDENT and easement.io.csv.COINCIDENT is COINCIDENT
    assert route.table_stations is curve.table_stations  # one rule for the stations of both tables


def _private(name: str) -> bool:
    return name.startswith("_") and not (name.startswith("__") and name.endswith("__"))  # __all__, __version__


def _private_imports(path: Path, root: Path = SRC) -> list[str]:
    """``from .x import _y`` (any depth of dots) in ``path``: a private name imported from another module.

    A package's ``__init__`` is no exception: none of easement's imports a private name either.
    """
    found = []
    for node in ast.walk(ast.parse(path.read_text("utf-8"))):
        if isinstance(node, ast.ImportFrom) and node.level and any(_private(a.name) for a in node.names):
            found.append(f"{path.relative_to(root).as_posix()}: from {'.' * node.level}{node.module or ''} import "
                         + ", ".join(a.name for a in node.names if _private(a.name)))
    return found


def _private_reads(path: Path, root: Path = SRC) -> set[str]:
    """``m._y`` in ``path`` where ``m`` is a name it imports (a module, or a class of another module)."""
    tree = ast.parse(path.read_text("utf-8"))
    imported = {(a.asname or a.name).split(".")[0] for node in ast.walk(tree)
                if isinstance(node, (ast.Import, ast.ImportFrom)) for a in node.names}
    return {f"{path.relative_to(root).as_posix()}: {node.value.id}.{node.attr}" for node in ast.walk(tree)
            if isinstance(node, ast.Attribute) and _private(node.attr) and isinstance(node.value, ast.Name)
            and node.value.id in imported}


def test_no_private_name_crosses_a_module():
    assert [p for path in sorted(SRC.rglob("*.py")) for p in _private_imports(path)] == []


def test_no_new_private_name_is_read_across_a_module():
    found = set().union(*(_private_reads(path) for path in sorted(SRC.rglob("*.py"))))
    assert found <= PRIVATE_READS, sorted(found - PRIVATE_READS)


def test_the_scans_see_a_private_name(tmp_path):
    # The scans can fail: each reports what it is there to forbid, and passes over the public and dunder names.
    path = tmp_path / "chain.py"
    path.write_text("from . import construct\nfrom .layout import _assemble, assemble, __all__\n"
                    "from ..app.alignment_spec import _number as number\nimport numpy as np\n"
                    "construct._check_form('bezier'), np.__version__, construct.design\n")
    assert _private_imports(path, tmp_path) == ["chain.py: from .layout import _assemble",
                                                "chain.py: from ..app.alignment_spec import _number"]
    assert _private_reads(path, tmp_path) == {"chain.py: construct._check_form"}
    assert sum(1 for _ in SRC.rglob("*.py")) > 100 and IO.is_relative_to(SRC)  # all of src/, io/ within it
