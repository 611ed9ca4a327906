"""Every kind of output the suite writes carries the provenance fields
(:class:`origami_msgs_py.provenance.Provenance`): the comparison bag's ``custom_data``,
``summary.json``, the ``.rrd`` recording property, origami_batch's CSV and NPZ, the
origami_report JSON, the sweep's ``runs.parquet`` schema metadata and the calibration's hinge
set and summary. Each is written by the code path the CLIs use, and read back as a user would
(YAML, JSON, CSV comments, numpy, pyarrow, Rerun's reader)."""

from __future__ import annotations

import json
import shutil
from dataclasses import fields
from pathlib import Path
from types import SimpleNamespace

import numpy as np
import pyarrow.parquet as pq
import yaml
from origami_msgs_py.provenance import PREFIX, SYNTHETIC, Provenance, sha256_of
from origami_sim.cli import batch, report
from origami_sim.compare.record import ComparisonBag
from origami_sim.compare.rerun_log import RerunLog
from origami_sim.compare.summary import write_json
from origami_twin.calibration.outputs import calibration_provenance
from origami_twin.sweep.design import design_runs
from origami_twin.sweep.spec import load_sweep
from origami_twin.sweep.store import ResultStore
from rerun.chunk import RrdReader

REPO = Path(__file__).resolve().parents[1]
BAG = REPO / "bags" / "cup_down_01"
SWEEP = REPO / "ros2_ws/src/origami_twin/origami_twin/sweep/examples/sector_angle_design.yaml"
FIELDS = {f.name for f in fields(Provenance)}


def assert_complete(record: dict[str, object], what: str) -> None:
    """Every field present, and the ones every output has (version, command, time) filled."""
    missing = FIELDS - set(record)
    assert not missing, f"{what}: provenance lacks {sorted(missing)}"
    for name in ("software_version", "command_line", "created_utc", "data"):
        assert record[name], f"{what}: empty provenance field {name}"


def test_every_output_kind_carries_the_provenance_fields(tmp_path: Path) -> None:
    trial = tmp_path / "cup_down_01"
    shutil.copytree(BAG, trial)
    provenance = Provenance.of_trial(trial, model="prototype.yaml", hinge_set="physical")
    assert provenance.data == SYNTHETIC and provenance.source_sha256 == sha256_of(BAG)

    # comparison bag: metadata.yaml custom_data, provenance/<field>
    ComparisonBag(tmp_path / "comparison_bag", provenance=provenance).close()
    info = yaml.safe_load((tmp_path / "comparison_bag" / "metadata.yaml").read_text())
    custom = info["rosbag2_bagfile_information"]["custom_data"]
    assert Provenance.from_metadata(custom) == provenance

    # summary.json: a "provenance" object
    summary = write_json(tmp_path / "summary.json", {"metrics": {}}, provenance=provenance)
    assert json.loads(summary.read_text())["provenance"] == provenance.as_dict()

    # .rrd: the recording property "provenance", one text value per field
    log = RerunLog(tmp_path / "comparison.rrd", provenance=provenance)
    log.close()
    recorded: dict[str, object] = {}
    for chunk in RrdReader(tmp_path / "comparison.rrd").stream():
        if chunk.entity_path == "/__properties/provenance":
            batch_ = chunk.to_record_batch()
            recorded |= {n: batch_.column(n).to_pylist()[-1] for n in batch_.schema.names}
    values = {name: value[0] for name, value in recorded.items() if name in FIELDS}
    assert values == provenance.as_dict()

    # origami_batch: CSV comment lines and the NPZ "provenance" array
    out = tmp_path / "batch"
    assert batch.main(["--preset", "cup_down", "--duration", "0.02", "--out", str(out),
                       "--no-progress"]) == 0
    comments = [line for line in out.with_suffix(".csv").read_text().splitlines()
                if line.startswith("# provenance/")]
    from_csv = dict(line[2:].split(": ", 1) for line in comments)
    assert_complete({k.removeprefix(PREFIX): v for k, v in from_csv.items()}, "batch CSV")
    npz = json.loads(str(np.load(out.with_suffix(".npz"))["provenance"]))
    assert_complete(npz, "batch NPZ")
    assert npz["data"] == SYNTHETIC and npz["source"] == "preset cup_down"

    # origami_report --json
    rows = tmp_path / "report.json"
    assert report.main(["--sets", "published-A1-rad", "--initial", "idealised", "--duration",
                        "0.02", "--json", str(rows), "--no-progress"]) == 0
    document = json.loads(rows.read_text())["provenance"]
    assert_complete(document, "report JSON")
    assert document["data"] == SYNTHETIC and document["hinge_set"] == "published-A1-rad"

    # sweep: runs.parquet schema metadata, provenance/<field>
    spec = load_sweep(SWEEP)
    store = ResultStore(tmp_path / "sweep", spec, design_runs(spec), resume=False)
    store.consolidate()
    metadata = pq.read_schema(store.final).metadata
    parquet = {k.decode().removeprefix(PREFIX): v.decode() for k, v in metadata.items()
               if k.startswith(PREFIX.encode())}
    assert_complete(parquet, "sweep Parquet")
    assert parquet["source_sha256"] == sha256_of(SWEEP) and parquet["data"] == SYNTHETIC

    # calibration: calibrated.yaml and calibration.json share this record
    trials = [SimpleNamespace(bag=trial, sha256=sha256_of(trial), truth={})]
    fit = SimpleNamespace(problem=SimpleNamespace(trials=trials,
                                                  pset=SimpleNamespace(law="tape_spring")))
    calibration = calibration_provenance(fit, "origami_calibrate bags/cup_down_01").as_dict()
    assert_complete(calibration, "calibration")
    assert calibration["data"] == SYNTHETIC  # from the bag's label, no truth needed
    assert calibration["source_sha256"] == provenance.source_sha256
