"""The topic table of the README, generated from the contract so the two cannot disagree."""

from __future__ import annotations

from origami_msgs_py import contract


def _qos(spec: contract.TopicSpec) -> str:
    qos = spec.qos
    parts = ["reliable" if qos.reliable else "best effort", f"depth {qos.depth}"]
    if qos.transient_local:
        parts.append("latched")
    return ", ".join(parts)


def markdown_table(subject: str = contract.SUBJECT) -> str:
    """Markdown table of every contract topic: name, type, frame, units, rate, QoS, content.

    ``<panel>`` stands for each of P1..P4.
    """
    rows = [
        "| topic | type | frame | units | rate | QoS | content |",
        "|---|---|---|---|---|---|---|",
    ]
    # The four panels share one row each for measured and predicted poses.
    specs = [s for s in contract.all_topics(subject) if not s.name.endswith(contract.PANELS[1:])]
    for spec in specs:
        if spec.name.endswith("/" + contract.PANELS[0]):
            source = spec.name.split("/")[1]
            spec = contract.panel_pose_topic("<panel>", subject, source)
        rate = f"{spec.rate_hz:g} Hz" if spec.rate_hz else "on event"
        rows.append(
            f"| `{spec.name}` | `{spec.msgtype}` | `{spec.frame_id or '-'}` | {spec.units} "
            f"| {rate} | {_qos(spec)} | {spec.description} |"
        )
    return "\n".join(rows) + "\n"


if __name__ == "__main__":
    print(markdown_table(), end="")
