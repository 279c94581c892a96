"""The layering of the package, enforced: which code may import which libraries and layers.

* only ``ros/`` imports rclpy or ROS message packages;
* only ``translation/`` imports torch or transformers;
* only ``planning/`` imports casadi;
* only ``viz/`` imports rerun;
* ``ltl/`` and ``synthesis/`` are pure: none of the above, and none of the package's other layers.

Imports are read with ``ast`` from every module, including those inside functions (a lazy
import is still an import), with relative imports resolved against the module's package.
"""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

PKG = Path(__file__).resolve().parent.parent / "nl2ltl_ros"
ROS_PACKAGES = {"rclpy", "rcl_interfaces", "builtin_interfaces", "rosidl_runtime_py", "rosidl_parser",
                "rosgraph_msgs", "launch", "launch_ros"}  # ament_index_python is plain Python
LIBRARY_OWNERS = {  # top-level import -> the one subpackage allowed to import it
    "torch": "translation", "transformers": "translation",
    "casadi": "planning",
    "rerun": "viz",
}
LAYERS = {"ros", "translation", "planning", "viz", "cli", "demo", "flight"}
PURE = {"ltl": {"ltl", "config_meta"}, "synthesis": {"synthesis", "ltl", "domain", "resources", "config_meta"}}


def _is_ros(top: str) -> bool:
    return top in ROS_PACKAGES or top.endswith("_msgs") or top.endswith("_interfaces") or top.startswith("rmw")


def _module_name(path: Path) -> list[str]:
    rel = path.relative_to(PKG.parent).with_suffix("")
    parts = list(rel.parts)
    return parts[:-1] if parts[-1] == "__init__" else parts


def imports_of(path: Path) -> list[tuple[str, int]]:
    """Absolute dotted names of every import in ``path``, with line numbers."""
    tree = ast.parse(path.read_text(encoding="utf-8"), filename=str(path))
    here = _module_name(path)
    package = here if path.name == "__init__.py" else here[:-1]
    out = []
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            out += [(a.name, node.lineno) for a in node.names]
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                base = package[: len(package) - (node.level - 1)]
                mod = ".".join(base + ([node.module] if node.module else []))
            else:
                mod = node.module or ""
            names = [f"{mod}.{a.name}" for a in node.names] if not node.module else [mod]
            out += [(n, node.lineno) for n in names]
    return out


def _layer(path: Path) -> str:
    parts = path.relative_to(PKG).parts
    return parts[0] if len(parts) > 1 else ""


def violations() -> list[str]:
    found = []
    for path in sorted(PKG.rglob("*.py")):
        layer, rel = _layer(path), path.relative_to(PKG.parent)
        for name, line in imports_of(path):
            parts = name.split(".")
            top = parts[0]
            where = f"{rel}:{line} imports {name}"
            if _is_ros(top) and layer != "ros":
                found.append(f"{where}: only nl2ltl_ros/ros/ may import rclpy or ROS messages")
            owner = LIBRARY_OWNERS.get(top)
            if owner and layer != owner:
                found.append(f"{where}: only nl2ltl_ros/{owner}/ may import {top}")
            if layer in PURE and top == "nl2ltl_ros" and len(parts) > 1 and parts[1] not in PURE[layer]:
                found.append(f"{where}: nl2ltl_ros/{layer}/ is pure (it may use {', '.join(sorted(PURE[layer]))})")
    return found


def test_the_scanner_sees_lazy_and_relative_imports(tmp_path):
    """The rule would be empty if the scanner missed imports inside functions or relative ones."""
    planner = imports_of(PKG / "planning" / "planner.py")
    names = {n for n, _ in planner}
    assert "nl2ltl_ros.planning.solve.Outcome" in names or "nl2ltl_ros.planning.solve" in names  # a lazy import
    assert "nl2ltl_ros.ltl.ast" in names  # ``from ..ltl.ast import ...``
    init = {n for n, _ in imports_of(PKG / "ltl" / "__init__.py")}
    assert "nl2ltl_ros.ltl.ast" in init  # ``from .ast import`` in a package's __init__


def test_every_layer_keeps_to_its_imports():
    bad = violations()
    assert not bad, "layering violations:\n  " + "\n  ".join(bad)


@pytest.mark.parametrize("layer", sorted(LAYERS | set(PURE)))
def test_every_layer_exists(layer):
    assert (PKG / layer / "__init__.py").is_file()


def private_imports(root: Path) -> list[str]:
    """``from x import _name`` anywhere under ``root``: a private name used outside its module."""
    out = []
    for f in sorted(root.rglob("*.py")):
        for node in ast.walk(ast.parse(f.read_text(encoding="utf-8"))):
            if isinstance(node, ast.ImportFrom):
                out += [f"{f.relative_to(root)}: {'.' * node.level}{node.module or ''}.{a.name}" for a in node.names
                        if a.name.startswith("_") and not a.name.startswith("__")]
    return out


def test_the_private_import_scanner_sees_relative_imports(tmp_path):
    (tmp_path / "a.py").write_text("from .b import _hidden, shown\nfrom x import __version__\n")
    assert private_imports(tmp_path) == ["a.py: .b._hidden"]


def test_no_private_name_is_imported_from_another_module():
    assert private_imports(PKG) == []
