"""The launch file, its parameter file and the viewer configs, checked statically: ``launch`` is
not installable in this venv, so the launch file is parsed (never imported) and every
executable, parameter, launch argument and file it names must exist."""

from __future__ import annotations

import ast
import importlib
import json
import re
from pathlib import Path

import yaml

SRC = Path(__file__).resolve().parents[1] / "ros2_ws" / "src"
TWIN = SRC / "origami_twin"
LAUNCH = TWIN / "launch" / "twin.launch.py"
EXTERNAL = {("rviz2", "rviz2")}
"""Executables of other ROS packages the launch file starts (not part of this workspace)."""
ROS_PARAMETERS = {"use_sim_time"}
"""Parameters every rclpy node declares itself."""


def console_scripts(package: str) -> dict[str, str]:
    """Executable -> ``module:function`` of a package's setup.py."""
    text = (SRC / package / "setup.py").read_text()
    return dict(re.findall(r'"([\w-]+) = ([\w.]+:\w+)"', text))


def launch_nodes() -> list[dict[str, object]]:
    """The keyword arguments of every ``Node(...)`` call in the launch file (constants only)."""
    nodes = []
    for call in ast.walk(ast.parse(LAUNCH.read_text())):
        if isinstance(call, ast.Call) and getattr(call.func, "id", "") == "Node":
            nodes.append(
                {
                    kw.arg: kw.value.value if isinstance(kw.value, ast.Constant) else kw.value
                    for kw in call.keywords
                }
            )
    return nodes


def declared_parameters(module: str) -> set[str]:
    """What a node module declares: its parameter table (``PARAMETERS``), else the quoted names
    in the module (every declared parameter is among them)."""
    table = getattr(importlib.import_module(module), "PARAMETERS", None)
    if table is not None:  # ParameterSpec rows, or (name, default, text) triples
        return {getattr(spec, "name", None) or spec[0] for spec in table}
    path = SRC / module.split(".")[0] / Path(*module.split(".")).with_suffix(".py")
    return set(re.findall(r'"(\w+)"', path.read_text()))


def test_every_executable_exists() -> None:
    nodes = launch_nodes()
    assert len(nodes) == 5
    for node in nodes:
        key = (node["package"], node["executable"])
        if key in EXTERNAL:
            continue
        assert node["executable"] in console_scripts(str(node["package"])), key


def test_every_parameter_is_declared_by_its_node() -> None:
    params = yaml.safe_load((TWIN / "config" / "twin.yaml").read_text())
    by_name = {str(n["name"]): n for n in launch_nodes()}
    for node_name, section in params.items():
        node = by_name[node_name]  # each section configures a launched node
        module = console_scripts(str(node["package"]))[str(node["executable"])].split(":")[0]
        declared = declared_parameters(module) | ROS_PARAMETERS
        unknown = set(section["ros__parameters"]) - declared
        assert not unknown, f"{node_name}: {sorted(unknown)} are not parameters of {module}"
    # Parameters given in the launch file itself ({"bag": ...}) are declared too.
    for node in by_name.values():
        for item in getattr(node.get("parameters"), "elts", []):
            if isinstance(item, ast.Dict):
                names = {k.value for k in item.keys if isinstance(k, ast.Constant)}
                if (node["package"], node["executable"]) in EXTERNAL:
                    assert names <= ROS_PARAMETERS
                    continue
                module = console_scripts(str(node["package"]))[str(node["executable"])]
                assert names <= declared_parameters(module.split(":")[0]), names


def test_every_launch_argument_used_is_declared() -> None:
    tree = ast.parse(LAUNCH.read_text())
    calls = [c for c in ast.walk(tree) if isinstance(c, ast.Call)]

    def args_of(name: str) -> set[str]:
        return {
            c.args[0].value
            for c in calls
            if getattr(c.func, "id", "") == name and c.args and isinstance(c.args[0], ast.Constant)
        }

    assert args_of("LaunchConfiguration") <= args_of("DeclareLaunchArgument")


def test_every_file_named_exists_and_is_installed() -> None:
    setup = (TWIN / "setup.py").read_text()
    text = LAUNCH.read_text()
    named = set(re.findall(r'"config" / "([\w.]+)"', text))
    assert named == {"twin.yaml", "twin.rviz"}
    shipped = {"twin.yaml", "twin.rviz", "twin.foxglove.json"}
    for name in shipped:
        assert (TWIN / "config" / name).is_file(), name
        assert f'"config/{name}"' in setup, f"{name} is not in origami_twin's data_files"
    assert '"launch/twin.launch.py"' in setup


def test_viewer_configs_show_the_contract_topics_in_the_palette() -> None:
    from origami_msgs_py import contract, palette

    rviz = yaml.safe_load((TWIN / "config" / "twin.rviz").read_text())
    topics = {
        d["Topic"]["Value"]
        for d in rviz["Visualization Manager"]["Displays"]
        if d["Class"] == "rviz_default_plugins/MarkerArray"
    }
    meshes = {s.name for s in contract.VIEWER_TOPICS}
    assert topics == meshes | {contract.MARKERS.name}
    assert rviz["Visualization Manager"]["Global Options"]["Fixed Frame"] == contract.WORLD_FRAME
    layout = json.loads((TWIN / "config" / "twin.foxglove.json").read_text())
    assert set(layout["configById"]["3D!panels"]["topics"]) == meshes | {contract.MARKERS.name}
    colors = {
        path["label"]: path["color"]
        for panel in layout["configById"].values()
        for path in panel.get("paths", [])
    }
    hex_of = {role: "#{:02x}{:02x}{:02x}".format(*rgb) for role, rgb in palette.ROLES.items()}
    assert colors["measured"] == hex_of["measured"]
    assert colors["predicted"] == hex_of["a_priori"]
    assert colors["theta1 residual"] == hex_of["residual"]
    plotted = {
        path["value"].split(".")[0]
        for panel in layout["configById"].values()
        for path in panel.get("paths", [])
    }
    assert plotted <= {s.name for s in contract.all_topics()}
