"""Which topics to replay and under which names (ROS-free)."""

from __future__ import annotations

import re
from collections.abc import Iterable, Sequence

from origami_msgs_py.bagio.errors import BagError, MissingTopicError


def select_topics(
    available: Iterable[str], names: Sequence[str] = (), regex: str = ""
) -> list[str]:
    """The topics to replay, in the bag's order.

    With neither ``names`` nor ``regex`` every topic is selected; otherwise the union of the
    named topics and those matching ``regex`` (``re.search``), as ``ros2 bag play --topics
    --regex`` does.

    Raises:
        MissingTopicError: A named topic is not in the bag (expected topics must be present).
        BagError: ``regex`` is not a valid regular expression.
    """
    topics = list(available)
    if not names and not regex:
        return topics
    if missing := sorted(set(names) - set(topics)):
        raise MissingTopicError(
            f"expected topic(s) not in the bag: {', '.join(missing)} "
            f"(the bag has {', '.join(topics) or 'no topics'})"
        )
    try:
        pattern = re.compile(regex) if regex else None
    except re.error as exc:
        raise BagError(f"topics_regex {regex!r} is not a valid regular expression: {exc}") from exc
    wanted = set(names)
    return [t for t in topics if t in wanted or (pattern is not None and pattern.search(t))]


def parse_remaps(rules: Sequence[str]) -> dict[str, str]:
    """``["from:=to", ...]`` to a mapping; :class:`BagError` names a malformed rule."""
    remaps: dict[str, str] = {}
    for rule in rules:
        source, sep, target = rule.partition(":=")
        if not sep or not source.strip() or not target.strip():
            raise BagError(f"remap rule {rule!r} is not of the form 'from:=to'")
        remaps[source.strip()] = target.strip()
    return remaps
