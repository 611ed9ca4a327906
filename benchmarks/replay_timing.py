"""Replay timing and load of ``vicon_replay`` (a benchmark, not a test).

1. 100 Hz over 30 s: a subscriber in another process (this one) measures the inter-message
   period from the middleware's receive timestamps: p50, p99, mean period error, lost messages.
2. Rate 10x, reliable QoS, four panel topics (4000 messages/s): every message must arrive, in
   order on each topic.
3. Peak memory (VmHWM of the replay process) replaying a 10-minute bag vs a 10-second bag.

The bags are synthetic (made here with ``ContractBagWriter``, seed 2026): panel poses at 100 Hz.
Ends with one line ``replay_timing: p50_ms=<> p99_ms=<> mean_period_error_pct=<> lost=<n>``.

Run: ``.venv/bin/python benchmarks/replay_timing.py``.
"""

from __future__ import annotations

import os
import sys
import tempfile
import time
from pathlib import Path
from typing import Any

import numpy as np
from origami_msgs_py import contract
from origami_msgs_py.bag import ContractBagWriter
from origami_msgs_py.convert import deserialize, rclpy_class
from origami_msgs_py.samples import PanelPose, Pose
from origami_twin.graph import RosGraph, claim_domain

T0 = 1_700_000_000_000_000_000
PERIOD_NS = 10_000_000
TOPICS = [contract.panel_pose_topic(p).name for p in contract.PANELS]
POSE_TYPE = "geometry_msgs/msg/TransformStamped"


def make_bag(path: Path, seconds: float, panels: tuple[str, ...]) -> Path:
    """Synthetic 100 Hz panel poses (seeded) for ``seconds`` of bag time."""
    rng = np.random.default_rng(2026)
    with ContractBagWriter(path) as writer:
        for k in range(round(seconds * 100) + 1):
            for panel in panels:
                q = np.array([0.0, 0.0, 0.0, 1.0]) + rng.normal(scale=1e-3, size=4)
                pose = Pose(rng.normal(scale=1e-3, size=3), q / np.linalg.norm(q))
                writer.write(PanelPose(T0 + k * PERIOD_NS, panel, pose))
    return path


def start(graph: RosGraph, bag: Path, name: str, **params: Any) -> Any:
    args = [sys.executable, "-m", "vicon_replay.nodes.replay_node", "--ros-args"]
    for key, value in {"bag": str(bag), **params}.items():
        text = str(value).lower() if isinstance(value, bool) else str(value)
        args += ["-p", f"{key}:={text}"]
    return graph.start(args, name)


def subscribe(
    graph: RosGraph, topics: list[str], depth: int | None = None
) -> dict[str, list[tuple[int, bytes]]]:
    """Raw subscriptions (on a node the graph keeps); each sample is kept with the middleware's
    receive time (ns)."""
    node = graph.node(f"probe_{len(graph._nodes)}")
    received: dict[str, list[tuple[int, bytes]]] = {t: [] for t in topics}
    for topic in topics:
        spec = contract.topic_by_name(topic)
        qos = spec.qos.to_rclpy()
        if depth is not None:
            qos.depth = depth

        def keep(data: bytes, info: Any, topic: str = topic) -> None:
            stamp = info.get("received_timestamp", 0) if isinstance(info, dict) else 0
            received[topic].append((stamp or time.time_ns(), data))

        node.create_subscription(rclpy_class(spec.msgtype), topic, keep, qos, raw=True)
    return received


def header_ns(data: bytes) -> int:
    stamp = deserialize(data, POSE_TYPE).header.stamp
    return stamp.sec * 1_000_000_000 + stamp.nanosec


def timing_100hz(graph: RosGraph, tmp: Path) -> dict[str, float]:
    bag = make_bag(tmp / "timing", 30.0, ("P1",))
    expected = 3001
    replay = start(
        graph, bag, "timing", start_paused=True, topics=f"[{TOPICS[0]}]", realtime_priority=50
    )
    received = subscribe(graph, [TOPICS[0]])
    graph.resume_when_matched()  # both sides of every stream matched first
    got = received[TOPICS[0]]
    graph.spin_until(lambda: len(got) >= expected, timeout=45.0)
    replay.wait(timeout=30.0)
    periods_ms = np.diff([t for t, _ in got]) / 1e6
    return {
        "p50_ms": float(np.percentile(periods_ms, 50)),
        "p99_ms": float(np.percentile(periods_ms, 99)),
        "p1_ms": float(np.percentile(periods_ms, 1)),
        "mean_period_error_pct": float((np.mean(periods_ms) - 10.0) / 10.0 * 100.0),
        "lost": expected - len(got),
        "replay_view": next(
            (line.strip() for line in graph.log("timing").splitlines() if "timing error" in line),
            "(no summary)",
        ),
    }


def reliable_10x(graph: RosGraph, tmp: Path) -> tuple[int, int, bool]:
    bag = make_bag(tmp / "fast", 30.0, contract.PANELS)
    replay = start(graph, bag, "fast", start_paused=True, rate=10.0, realtime_priority=50)
    received = subscribe(graph, TOPICS, depth=1000)  # the node scales its depth by 10 too
    graph.resume_when_matched()  # both sides of every stream matched first
    expected = 3001 * len(TOPICS)
    graph.spin_until(lambda: sum(len(v) for v in received.values()) >= expected, timeout=60.0)
    replay.wait(timeout=30.0)
    in_order = all(
        all(np.diff([header_ns(d) for _, d in items]) > 0) for items in received.values()
    )
    return expected, sum(len(v) for v in received.values()), in_order


def peak_rss_mib(graph: RosGraph, bag: Path, name: str) -> tuple[float, float]:
    """VmHWM (MiB) of a replay at rate 1000 without subscribers, and its wall time (s)."""
    began = time.monotonic()
    replay = start(graph, bag, name, rate=1000.0, clock_frequency=0.0)
    status = Path(f"/proc/{replay.pid}/status")
    peak = 0.0
    while replay.poll() is None:
        try:
            for line in status.read_text().splitlines():
                if line.startswith("VmHWM:"):
                    peak = max(peak, int(line.split()[1]) / 1024)
        except OSError:
            break
        time.sleep(0.05)
    return peak, time.monotonic() - began


def realtime() -> str:
    """SCHED_FIFO for this process's threads to come (the middleware's receive threads too),
    so that the measuring side is not what a loaded machine delays."""
    try:
        os.sched_setscheduler(0, os.SCHED_FIFO, os.sched_param(40))
    except (OSError, ValueError) as exc:
        return f"normal scheduling ({exc})"
    return "SCHED_FIFO"


def main() -> None:
    print(f"load average {os.getloadavg()[0]:.1f} on {os.cpu_count()} cores; subscriber {realtime()}")
    with tempfile.TemporaryDirectory(prefix="replay_timing_") as tmp_name, claim_domain() as domain:
        tmp = Path(tmp_name)
        graph = RosGraph(domain, tmp)
        try:
            timing = timing_100hz(graph, tmp)
            print(
                f"100 Hz over 30 s, subscriber in another process: period p50 "
                f"{timing['p50_ms']:.3f} ms, p99 {timing['p99_ms']:.3f} ms, p1 "
                f"{timing['p1_ms']:.3f} ms, mean period error "
                f"{timing['mean_period_error_pct']:+.4f} %, lost {timing['lost']}"
            )
            print(f"  replay's own view: {timing['replay_view']}")
            expected, got, in_order = reliable_10x(graph, tmp)
            print(
                f"rate 10x, reliable, 4 topics: {got} of {expected} received, "
                f"{'in order' if in_order else 'OUT OF ORDER'} on every topic"
            )
            short = make_bag(tmp / "short", 10.0, contract.PANELS)
            long = make_bag(tmp / "long", 600.0, contract.PANELS)
            short_rss, short_s = peak_rss_mib(graph, short, "short")
            long_rss, long_s = peak_rss_mib(graph, long, "long")
            print(
                f"peak RSS: 10-minute bag {long_rss:.1f} MiB ({long_s:.1f} s at rate 1000), "
                f"10-second bag {short_rss:.1f} MiB ({short_s:.1f} s): "
                f"{(long_rss / short_rss - 1) * 100:+.1f} %"
            )
        finally:
            graph.close()
    print(
        f"replay_timing: p50_ms={timing['p50_ms']:.3f} p99_ms={timing['p99_ms']:.3f} "
        f"mean_period_error_pct={timing['mean_period_error_pct']:.4f} lost={timing['lost']}"
    )


if __name__ == "__main__":
    main()
