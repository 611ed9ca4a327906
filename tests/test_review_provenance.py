"""Provenance in every output: the comparison bag's custom_data, summary.json, CSV and NPZ
metadata (the .rrd recording property is checked in test_rerun_log.py); the source checksum
and the synthetic label come from the trial itself."""

from __future__ import annotations

import json
import shutil
from pathlib import Path

import yaml
from origami_msgs_py.provenance import PREFIX, Provenance, sha256_of
from origami_sim.compare.record import ComparisonBag
from origami_sim.compare.summary import write_json

BAGS = Path(__file__).resolve().parents[1] / "bags"
FIELDS = {
    "source",
    "source_sha256",
    "data",
    "model",
    "hinge_set",
    "software_version",
    "command_line",
    "created_utc",
}


def test_a_trial_provenance_names_its_source_checksum_and_label(tmp_path: Path) -> None:
    bag = tmp_path / "cup_down_01"
    shutil.copytree(BAGS / "cup_down_01", bag)
    provenance = Provenance.of_trial(bag, model="model.yaml", hinge_set="physical")
    assert set(provenance.as_dict()) == FIELDS
    assert provenance.data == "synthetic"  # the shipped bags are labelled SYNTHETIC
    assert provenance.source_sha256 == sha256_of(BAGS / "cup_down_01")
    assert "origami_sim" in provenance.software_version and provenance.command_line
    meta = bag / "metadata.yaml"
    meta.write_text(meta.read_text().replace("synthetic: 'true'", "synthetic: 'false'"))
    relabelled = Provenance.of_trial(bag)
    assert relabelled.data == "measured" and relabelled.source_sha256 != provenance.source_sha256
    assert Provenance.of_trial(tmp_path / "absent").data == "unknown"


def test_the_comparison_bag_carries_the_provenance(tmp_path: Path) -> None:
    provenance = Provenance.of_process(source="bags/cup_down_01", data="synthetic")
    bag = ComparisonBag(tmp_path / "comparison_bag", provenance=provenance)
    bag.close()
    info = yaml.safe_load((tmp_path / "comparison_bag" / "metadata.yaml").read_text())
    custom = info["rosbag2_bagfile_information"]["custom_data"]
    assert Provenance.from_metadata(custom) == provenance
    assert {k.removeprefix(PREFIX) for k in custom} == FIELDS
    default = ComparisonBag(tmp_path / "live_bag")  # the comparator's: version, command line
    default.close()
    info = yaml.safe_load((tmp_path / "live_bag" / "metadata.yaml").read_text())
    assert info["rosbag2_bagfile_information"]["custom_data"][PREFIX + "software_version"]


def test_summary_json_carries_the_provenance(tmp_path: Path) -> None:
    provenance = Provenance.of_process(source="trial", data="measured")
    path = write_json(tmp_path / "summary.json", {"metrics": {"x_s": 1.0}}, provenance=provenance)
    document = json.loads(path.read_text())
    assert document["provenance"] == provenance.as_dict()
    path = write_json(tmp_path / "default.json", {"metrics": {}})
    assert set(json.loads(path.read_text())["provenance"]) == FIELDS


def test_csv_header_and_metadata_round_trip() -> None:
    provenance = Provenance.of_process(source="a\nb", data="synthetic")
    lines = provenance.csv_header().splitlines()
    assert len(lines) == len(FIELDS) and all(line.startswith("# provenance/") for line in lines)
    assert "# provenance/source: a b" in lines  # one line per field, whatever the value
    assert Provenance.from_metadata(json.loads(json.dumps(provenance.as_metadata()))) == provenance


def test_the_campaign_recording_compares_the_trials_with_their_provenance(tmp_path: Path) -> None:
    from origami_twin.campaign import CAMPAIGN_TIMELINE, write_campaign_rrd
    from origami_twin.trial import TrialResult
    from rerun.chunk import RrdReader

    def trial(name: str, orientation: str, measured_s: float) -> TrialResult:
        metrics = {
            "measured/deployment_time_s": measured_s,
            "predicted/deployment_time_s": measured_s + 0.01,
            "deployment_time_error_s": 0.01,
            "fold_4_3/theta1/rmse_rad": 0.01,
            "measured/overshoot_rad": 0.1,
            "predicted/overshoot_rad": 0.1,
        }
        provenance = {"source": f"bags/{name}", "data": "synthetic"}
        return TrialResult(name, orientation, metrics, {}, True, None, provenance)

    results = [trial("cup_up_01", "cup_up", 0.6), trial("cup_down_01", "cup_down", 0.5)]
    path = write_campaign_rrd(results, tmp_path / "campaign.rrd")
    times: dict[str, list[int]] = {}
    sources: list[object] = []
    for chunk in RrdReader(path).stream():
        batch = chunk.to_record_batch()
        if chunk.entity_path.startswith("/deployment_time/") and not chunk.is_static:
            times[chunk.entity_path] = batch.column(CAMPAIGN_TIMELINE).to_pylist()
        if chunk.entity_path.startswith("/__properties/trial_"):
            sources += batch.column("source").to_pylist()
    assert times["/deployment_time/measured/cup_up"] == [0]
    assert times["/deployment_time/measured/cup_down"] == [1]
    assert times["/deployment_time/predicted/cup_down"] == [1]
    assert sorted(str(s) for s in sources) == ["['bags/cup_down_01']", "['bags/cup_up_01']"]
