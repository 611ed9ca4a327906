"""Node parameters as data: the tables check values with one-line errors, declare typed rclpy
descriptors with ranges, and are what the README documents (ROS-free, no DDS)."""

from __future__ import annotations

import math

import pytest
from origami_msgs_py.parameters import (
    ParameterError,
    ParameterSpec,
    check,
    help_text,
    markdown_table,
    wants_help,
)
from origami_sim import prediction_stream
from origami_sim.compare import comparator_options
from vicon_replay import replay_options
from vicon_replay.replay_options import ReplayOptions

TABLES = {
    "vicon_replay": replay_options.PARAMETERS,
    "origami_sim": prediction_stream.PARAMETERS,
    "comparator": comparator_options.PARAMETERS,
}


@pytest.mark.parametrize("node", TABLES)
def test_every_default_passes_its_own_check(node: str) -> None:
    table = TABLES[node]
    assert len({spec.name for spec in table}) == len(table), "a name is declared twice"
    given = {spec.name: ("x.mcap" if spec.required else None) for spec in table}
    values = check(table, given)
    assert set(values) == {spec.name for spec in table}


@pytest.mark.parametrize(
    ("value", "words"),
    [
        (2, ["rate:=2", "an integer", "a double", "> 0", "rate:=1.0"]),
        ("fast", ["rate:=fast", "a string", "a double"]),
        (0.0, ["rate:=0.0", "out of range", "> 0"]),
        (-1.0, ["rate:=-1.0", "out of range"]),
        (math.nan, ["out of range"]),
    ],
)
def test_a_wrong_value_is_one_line_naming_parameter_value_and_expectation(value, words) -> None:
    spec = next(s for s in replay_options.PARAMETERS if s.name == "rate")
    with pytest.raises(ParameterError) as error:
        spec.check(value)
    text = str(error.value)
    assert "\n" not in text
    for word in words:
        assert word in text, text


def test_string_arrays_choices_integers_and_required() -> None:
    topics = ParameterSpec("topics", "string_array", (), "topics")
    assert topics.check(["/a", "/b"]) == ("/a", "/b")
    assert topics.check(None) == ()
    with pytest.raises(ParameterError, match=r"topics:=/a is a string; expected a string array"):
        topics.check("/a")
    variant = next(s for s in prediction_stream.PARAMETERS if s.name == "integrator")
    with pytest.raises(ParameterError, match="'rk4', 'adaptive'"):
        variant.check("euler")
    priority = next(s for s in replay_options.PARAMETERS if s.name == "realtime_priority")
    assert priority.check(99) == 99
    with pytest.raises(ParameterError, match="0 to 99"):
        priority.check(100)
    with pytest.raises(ParameterError, match="is a bool; expected an integer"):
        priority.check(True)
    with pytest.raises(ParameterError, match="parameter bag is required"):
        ReplayOptions.from_parameters({"bag": ""})


def test_options_are_validated_across_parameters() -> None:
    with pytest.raises(ParameterError, match="until"):
        ReplayOptions.from_parameters({"bag": "b", "until": 0.1, "start_offset": 0.5})
    assert ReplayOptions.from_parameters({"bag": "b", "rate": 2.0}).rate == 2.0
    with pytest.raises(ParameterError, match="step"):
        prediction_stream.options_from(
            check(prediction_stream.PARAMETERS, {"step": 0.1, "publish_rate": 100.0})
        )


def test_descriptors_carry_type_ranges_and_read_only() -> None:
    from rcl_interfaces.msg import ParameterType

    by_name = {s.name: s.descriptor() for s in replay_options.PARAMETERS}
    rate = by_name["rate"]
    assert rate.type == ParameterType.PARAMETER_DOUBLE and not rate.read_only
    assert rate.floating_point_range[0].from_value == 0.0 and "> 0" in rate.additional_constraints
    priority = by_name["realtime_priority"]
    assert priority.read_only and priority.integer_range[0].to_value == 99
    assert by_name["topics"].type == ParameterType.PARAMETER_STRING_ARRAY
    offset = {s.name: s.descriptor() for s in comparator_options.PARAMETERS}["max_wait_s"]
    assert "(s)" in offset.description


def test_help_lists_every_parameter_and_is_asked_before_ros_args() -> None:
    text = help_text("vicon_replay", replay_options.SUMMARY, replay_options.PARAMETERS)
    for spec in replay_options.PARAMETERS:
        assert f"  {spec.name} " in text
    assert wants_help(["--help"]) and wants_help(["-h", "--ros-args"])
    assert not wants_help(["--ros-args", "-p", "bag:=x"])


def test_markdown_rows_are_one_per_parameter() -> None:
    for table in TABLES.values():
        rows = markdown_table(table).splitlines()
        assert len(rows) == 2 + len(table)
        assert all(row.replace("\\|", "").count("|") == 7 for row in rows), "an unescaped |"
