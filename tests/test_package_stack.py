"""The packages stack, and every package.xml tells the truth about what its code imports.

``origami_msgs_py`` (contract) <- ``origami_sim`` (model, engine, hinges, comparison core, nodes)
<- ``vicon_replay`` (replay, importers, the measured side) <- ``origami_twin`` (orchestration).
Every import in a package's modules (read with :mod:`ast`, lazy imports inside functions
included) must be the standard library, the package itself, a package below it in the stack, or
a third-party module whose key the package.xml declares. A new upward or undeclared import fails.
"""

from __future__ import annotations

import ast
import sys
import xml.etree.ElementTree as ET
from pathlib import Path

import pytest

SRC = Path(__file__).resolve().parents[1] / "ros2_ws" / "src"
STACK = ("origami_msgs_py", "origami_sim", "vicon_replay", "origami_twin")
"""Bottom to top: a package may import only those before it."""

KEY_OF_MODULE = {
    "numpy": "python3-numpy",
    "scipy": "python3-scipy",
    "numba": "python3-numba",
    "llvmlite": "python3-numba",  # numba's compiler, installed with it
    "yaml": "python3-yaml",
    "tqdm": "python3-tqdm",
    "matplotlib": "python3-matplotlib",
    "rosbags": "python3-rosbags-pip",
    # zstd for compressed bags: the stdlib module from Python 3.14, its backport before; the
    # backport is a dependency of rosbags, so the rosbags key brings it.
    "compression": "python3-rosbags-pip",
    "backports": "python3-rosbags-pip",
    "rerun": "python3-rerun-sdk-pip",
    "ezc3d": "python3-ezc3d-pip",
    "dask": "python3-dask-pip",
    "distributed": "python3-distributed-pip",
    "bokeh": "python3-bokeh-pip",
    "pyarrow": "python3-pyarrow-pip",
    "SALib": "python3-salib-pip",
    "emcee": "python3-emcee-pip",
    "corner": "python3-corner-pip",
}
"""Third-party import name -> the package.xml key that installs it (ROS packages: their name)."""
ROS_MODULES = {
    "rclpy", "rcl_interfaces", "std_msgs", "std_srvs", "geometry_msgs", "sensor_msgs",
    "visualization_msgs", "diagnostic_msgs", "rosgraph_msgs", "builtin_interfaces", "test_msgs",
}


def imported_modules(package: str) -> dict[str, list[str]]:
    """Top-level module -> the files (relative to the package) that import it."""
    found: dict[str, list[str]] = {}
    for path in sorted((SRC / package / package).rglob("*.py")):
        for node in ast.walk(ast.parse(path.read_text(), filename=str(path))):
            if isinstance(node, ast.Import):
                names = [alias.name for alias in node.names]
            elif isinstance(node, ast.ImportFrom) and node.level == 0 and node.module:
                names = [node.module]
            else:
                continue
            for name in names:
                top = name.split(".")[0]
                if top not in sys.stdlib_module_names:
                    found.setdefault(top, []).append(str(path.relative_to(SRC / package)))
    return found


def declared_keys(package: str) -> set[str]:
    root = ET.parse(SRC / package / "package.xml").getroot()
    return {
        element.text.strip()
        for tag in ("depend", "exec_depend", "build_depend")
        for element in root.iter(tag)
        if element.text
    }


def test_every_package_of_the_workspace_is_in_the_stack() -> None:
    assert sorted(p.name for p in SRC.iterdir() if (p / "package.xml").is_file()) == sorted(STACK)


@pytest.mark.parametrize("package", STACK)
def test_no_import_runs_up_the_stack(package: str) -> None:
    allowed = set(STACK[: STACK.index(package) + 1])
    upward = {
        module: files
        for module, files in imported_modules(package).items()
        if module in STACK and module not in allowed
    }
    assert not upward, f"{package} imports packages above it in the stack: {upward}"


@pytest.mark.parametrize("package", STACK)
def test_package_xml_declares_every_import(package: str) -> None:
    declared = declared_keys(package)
    missing: dict[str, list[str]] = {}
    for module, files in imported_modules(package).items():
        if module == package:
            continue
        if module in STACK or module in ROS_MODULES:
            key = module
        elif module in KEY_OF_MODULE:
            key = KEY_OF_MODULE[module]
        else:
            pytest.fail(f"{package}: {files[0]} imports {module!r}, which has no package.xml key here")
        if key not in declared:
            missing[key] = files
    assert not missing, f"{package}/package.xml does not declare: {missing}"


def test_the_check_catches_an_upward_import(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    """A module of the contract that imports the twin is found (the check can fail)."""
    fake = tmp_path / "origami_msgs_py" / "origami_msgs_py"
    fake.mkdir(parents=True)
    (fake / "bad.py").write_text("def f():\n    from origami_twin import trial\n")
    monkeypatch.setattr(sys.modules[__name__], "SRC", tmp_path)
    assert "origami_twin" in imported_modules("origami_msgs_py")
    with pytest.raises(AssertionError, match="above it in the stack"):
        test_no_import_runs_up_the_stack("origami_msgs_py")
