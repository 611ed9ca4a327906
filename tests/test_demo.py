"""The main job end to end: ``python -m origami_twin.demo`` on the shipped default bag at 5x
starts vicon_replay, origami_sim and the comparator as three processes and leaves the
comparison bag (counts equal to what was replayed), a verified .rrd holding every stream with
the bag's values, and the summary in one folder, each naming the trial it was made from; then
the trial beside its a-priori, leave-one-out and self-fit twins (table, twins.rrd, twins.json)."""

from __future__ import annotations

import importlib.util
import json
import sys
from pathlib import Path

import pytest
from origami_msgs_py.provenance import SYNTHETIC, Provenance, custom_data, sha256_of
from origami_twin.demo import REPLAY_SUMMARY, DemoError, default_bag, replayed_counts
from test_comparator_replay import check_outputs

BAGS = Path(__file__).resolve().parents[1] / "bags"

pytestmark = [pytest.mark.ros, pytest.mark.slow]


def _missing() -> str | None:
    try:
        default_bag(BAGS)
    except DemoError as exc:
        return f"no shipped default bag yet ({exc})"
    if importlib.util.find_spec("origami_sim.nodes.sim_node") is None:
        return "the origami_sim simulator node (origami_sim/nodes/sim_node.py) is not there yet"
    return None


@pytest.mark.timeout(900)  # a cold simulator compiles its kernels first (minutes)
@pytest.mark.skipif(_missing() is not None, reason=str(_missing()))
def test_demo_replays_the_default_bag_through_three_processes(ros_graph, tmp_path: Path) -> None:
    out = tmp_path / "out"
    demo = ros_graph.start(
        [
            sys.executable,
            "-m",
            "origami_twin.demo",
            "--out",
            out,
            "--bags",
            BAGS,
            "--rate",
            "5",
            "--domain-id",
            str(ros_graph.domain_id),
        ],
        "demo",
    )
    assert demo.wait(timeout=600) == 0, ros_graph.log("demo")
    printed = ros_graph.log("demo")
    assert f"rerun {out / 'comparison.rrd'}" in printed and "Comparison summary" in printed
    replayed = replayed_counts(out / REPLAY_SUMMARY)
    recorded = check_outputs(out, replayed)
    summary = json.loads((out / "summary.json").read_text())
    assert summary["recorded"] == recorded
    assert recorded.get("/predicted/hinge_states", 0) > 0, "the simulator published nothing"
    # Provenance: the summary and the comparison bag name the replayed trial and its checksum.
    trial = default_bag(BAGS)
    stated = Provenance(**summary["provenance"])
    assert (stated.source, stated.data) == (str(trial), SYNTHETIC)
    assert stated.source_sha256 == sha256_of(trial)
    assert Provenance.from_metadata(custom_data(out / "comparison_bag")) == stated
    # The trial beside its three twins (shipped calibration, fits/demo/cup_down_01).
    assert "Calibrated twins: cup_down_01" in printed, printed
    assert f"rerun {out / 'twins.rrd'}" in printed and (out / "twins.rrd").stat().st_size > 1000
    twins = json.loads((out / "twins.json").read_text())["twins"]
    assert list(twins) == ["a_priori", "leave_one_out", "self_fit"]
    rmse = [twins[k]["metrics"]["theta1_rmse_deg"] for k in twins]
    assert rmse[2] < rmse[1] < rmse[0], rmse  # the drop in residuals the demo shows
