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
    "ruamel": "python3-rosbags-pip",  # ruamel.yaml: rosbags' own YAML library, installed with it
}
"""Third-party import name -> the package.xml key that installs it (ROS packages: their name)."""
PIP_ONLY = {
    "rerun": "rerun-sdk",
    "ezc3d": "ezc3d",
    "dask": "dask",
    "distributed": "distributed",
    "bokeh": "bokeh",
    "pyarrow": "pyarrow",
    "SALib": "SALib",
    "emcee": "emcee",
    "corner": "corner",
}
"""Third-party import name -> its PyPI distribution, for what has no rosdep key: not in any
package.xml (``rosdep install`` would fail on an unknown key), pinned in requirements.txt and
stated in the README."""
ROSDEP_KEYS = {
    "python3-numpy", "python3-scipy", "python3-numba", "python3-yaml", "python3-tqdm",
    "python3-matplotlib", "python3-rosbags-pip", "python3-pytest",
}
"""Non-ROS keys the package.xml files use, each checked to exist in the public rosdep database
(ros/rosdistro ``rosdep/python.yaml``, August 2026); neither rerun-sdk nor ezc3d has a key there."""
ROS_PACKAGES = {"launch", "launch_ros", "ament_index_python", "rviz2"}
"""ROS packages declared for files that are not Python modules (the launch file)."""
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
        elif module in PIP_ONLY:
            continue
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


@pytest.mark.parametrize("package", STACK)
def test_every_package_xml_key_resolves(package: str) -> None:
    """``rosdep install --from-paths src``: every key is a ROS package or a public rosdep key."""
    ros = ROS_MODULES | set(STACK) | ROS_PACKAGES
    unknown = {key for key in declared_keys(package) if key not in ros and key not in ROSDEP_KEYS}
    assert not unknown, f"{package}/package.xml: not rosdep keys: {sorted(unknown)}"


def test_pip_only_packages_are_pinned() -> None:
    pins = (SRC.parents[1] / "requirements.txt").read_text().splitlines()
    for distribution in PIP_ONLY.values():
        assert any(line.startswith(f"{distribution}==") for line in pins), distribution


def test_pip_only_packages_are_stated_in_the_readme() -> None:
    readme = (SRC.parents[1] / "README.md").read_text()
    paragraph = next((p for p in readme.split("\n\n") if "no rosdep key" in p), "")
    assert all(name in paragraph for name in PIP_ONLY.values()), "README: state what is pip-only"
