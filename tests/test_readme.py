"""The README documents what the code does."""

from __future__ import annotations

from pathlib import Path

import pytest
from origami_msgs_py import parameters
from origami_msgs_py.table import markdown_table
from origami_sim import panel_markers, prediction_stream
from origami_sim.compare import comparator_options
from vicon_replay import replay_options

README = Path(__file__).resolve().parents[1] / "README.md"


def test_topic_table_matches_the_contract() -> None:
    text = README.read_text()
    table = text.split("<!-- topic-table:begin -->\n", 1)[1].split("<!-- topic-table:end -->", 1)[0]
    assert table == markdown_table(), "regenerate with: python -m origami_msgs_py.table"


@pytest.mark.parametrize(
    ("node", "table", "module"),
    [
        ("vicon_replay", replay_options.PARAMETERS, "vicon_replay.replay_options"),
        ("origami_sim", prediction_stream.PARAMETERS, "origami_sim.prediction_stream"),
        ("comparator", comparator_options.PARAMETERS, "origami_sim.compare.comparator_options"),
        ("panel_markers", panel_markers.PARAMETERS, "origami_sim.panel_markers"),
    ],
)
def test_parameter_tables_match_the_nodes_tables(node, table, module) -> None:
    """The README's parameter tables are generated from the tables the nodes declare from."""
    text = README.read_text()
    begin, end = f"<!-- parameters:{node}:begin -->\n", f"<!-- parameters:{node}:end -->"
    assert begin in text and end in text, f"README has no {begin.strip()} ... {end} markers"
    documented = text.split(begin, 1)[1].split(end, 1)[0]
    assert documented == parameters.markdown_table(table), (
        f"regenerate the table between the markers with: python -m {module}"
    )


def test_the_two_commands_are_documented() -> None:
    text = README.read_text()
    assert "make demo" in text and "make test" in text
