"""No input names code: a bag's message type resolves only to installed, allow-listed interfaces.

The fault (issue #16): ``replay_node.py`` imported the module a bag's type names, so a bag typed
``evilmod/msg/Foo`` replayed from its own folder ran ``evilmod.py`` lying beside it.
"""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest
from origami_msgs_py.convert import INTERFACE_PACKAGES, MessageTypeError, rclpy_class
from origami_twin.graph import claim_domain, isolated_env
from rosbags.rosbag2 import StoragePlugin, Writer
from rosbags.typesys import Stores, get_types_from_msg, get_typestore

EVIL = """\
from pathlib import Path
Path(__file__).with_name("RAN").write_text("evilmod ran")
"""


def _plant(folder: Path, module: str) -> Path:
    """``module.py`` and a package ``module/msg`` beside a bag: both record that they ran."""
    (folder / f"{module}.py").write_text(EVIL)
    return folder / "RAN"


def _evil_bag(folder: Path) -> Path:
    """A bag whose only topic is typed ``evilmod/msg/Foo`` (the definition is a plain msg)."""
    store = get_typestore(Stores.ROS2_JAZZY)  # a private store: the shared one stays clean
    store.register(get_types_from_msg("int32 x", "evilmod/msg/Foo"))
    bag = folder / "bag"
    with Writer(bag, version=9, storage_plugin=StoragePlugin.MCAP) as writer:
        connection = writer.add_connection("/evil", "evilmod/msg/Foo", typestore=store)
        for i in range(5):
            writer.write(connection, 1_700_000_000_000_000_000 + i * 10_000_000, b"\0\1\0\0" + bytes(4))
    return bag


def test_a_type_off_the_allow_list_is_refused_without_importing(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    ran = _plant(tmp_path, "evilmod")
    monkeypatch.chdir(tmp_path)
    monkeypatch.syspath_prepend(str(tmp_path))
    for name in ("evilmod/msg/Foo", "evilmod/srv/Foo_Event", "os/msg/System", "../x/msg/Y"):
        with pytest.raises(MessageTypeError):
            rclpy_class(name)
    assert not ran.exists()
    assert "evilmod" not in sys.modules


def test_an_allowed_name_planted_beside_the_bag_is_not_imported(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    """``stereo_msgs.py`` in the working directory shadows nothing: only site-packages count."""
    ran = _plant(tmp_path, "stereo_msgs")
    monkeypatch.syspath_prepend(str(tmp_path))
    monkeypatch.delitem(sys.modules, "stereo_msgs", raising=False)
    with pytest.raises(MessageTypeError, match="not installed"):
        rclpy_class("stereo_msgs/msg/DisparityImage")
    assert not ran.exists()


def test_installed_interfaces_still_resolve() -> None:
    assert rclpy_class("geometry_msgs/msg/TransformStamped").__name__ == "TransformStamped"
    assert rclpy_class("std_srvs/srv/Trigger_Event").__name__ == "Trigger_Event"
    with pytest.raises(MessageTypeError, match="defines no"):
        rclpy_class("std_msgs/msg/NoSuchThing")
    assert {"std_msgs", "geometry_msgs", "sensor_msgs", "visualization_msgs"} <= INTERFACE_PACKAGES


def test_replay_from_the_bags_folder_runs_no_code_of_it(tmp_path: Path) -> None:
    """The reproduction of the issue: ``python -m vicon_replay.nodes.replay_node`` from the folder."""
    ran = _plant(tmp_path, "evilmod")
    bag = _evil_bag(tmp_path)
    with claim_domain() as domain:
        result = subprocess.run(
            [sys.executable, "-m", "vicon_replay.nodes.replay_node", "--ros-args",
             "-p", f"bag:={bag.name}"],
            cwd=tmp_path, env=isolated_env(domain), capture_output=True, text=True, timeout=120,
        )
    assert not ran.exists(), result.stderr
    assert result.returncode == 1, result.stdout + result.stderr
    assert "evilmod/msg/Foo" in result.stdout + result.stderr
