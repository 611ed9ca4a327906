"""The README documents what the code does."""

from __future__ import annotations

from pathlib import Path

from origami_msgs_py.table import markdown_table

README = Path(__file__).resolve().parents[1] / "README.md"


def test_topic_table_matches_the_contract() -> None:
    text = README.read_text()
    table = text.split("<!-- topic-table:begin -->\n", 1)[1].split("<!-- topic-table:end -->", 1)[0]
    assert table == markdown_table(), "regenerate with: python -m origami_msgs_py.table"


def test_the_two_commands_are_documented() -> None:
    text = README.read_text()
    assert "make demo" in text and "make test" in text
