"""The comparator's parameters (one table) and the settings they make (ROS-free).

:data:`PARAMETERS` is the one description of ``comparator``'s parameters: the node declares them
from it, ``--help`` prints it, and the README's table is generated from it
(``python -m origami_sim.compare.comparator_options``). :func:`settings_from` turns the values
(s, deg) into the session's settings (ns, rad); :func:`output_paths` places the outputs;
:func:`provenance_from` says what they are made from; :func:`input_topics` lists what is compared.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from pathlib import Path
from typing import Any

from origami_msgs_py import contract
from origami_msgs_py.parameters import ParameterSpec, markdown_table
from origami_msgs_py.provenance import Provenance

from origami_sim.compare.align import AlignTolerances
from origami_sim.compare.metrics import MetricSettings
from origami_sim.compare.session import SessionSettings

NODE_NAME = "comparator"
SUMMARY = (
    "Compares the measured and predicted streams live: residuals, pose errors and metrics on "
    "/comparison/*, a comparison bag, a Rerun .rrd and summary.json (kept on Ctrl-C)."
)
NS_PER_S = 1_000_000_000

P = ParameterSpec
PARAMETERS: tuple[ParameterSpec, ...] = (
    P("output_dir", "string", "out", "Folder of the outputs (bag, .rrd, summary.json)"),
    P("rrd_path", "string", "", "Rerun file; empty = `<output_dir>/comparison.rrd`"),
    P("bag_path", "string", "", "Comparison bag directory; empty = `<output_dir>/comparison_bag`"),
    P("summary_path", "string", "", "Metrics JSON; empty = `<output_dir>/summary.json`"),
    P("overwrite", "bool", False, "Replace existing outputs (bag, .rrd, summary); "
      "otherwise refuse to start"),
    P("viewer_url", "string", "", "Also stream to a running viewer, e.g. "
      "`rerun+http://127.0.0.1:9876/proxy`"),
    P("recording_name", "string", "", "Recording name shown in Rerun; empty = the source's "
      "name (else the bag's)"),
    P("source", "string", "", "The trial the inputs come from (bag or motion-capture file), "
      "named with its checksum in every output's provenance; empty = `live ROS graph`"),
    P("hinge_set", "string", "", "Hinge set or calibration file of the prediction, for the "
      "provenance"),
    P("prediction", "string", "a_priori", "Which twin the prediction is: its colour in Rerun",
      choices=("a_priori", "calibrated")),
    P("model", "string", "", "Model file for panel meshes and hinge frames; empty = the "
      "packaged `prototype.yaml`"),
    P("variant", "string", "4dof", "Model variant whose hinge frames are drawn",
      choices=("1dof", "4dof")),
    P("subject", "string", contract.SUBJECT, "Vicon subject of the panel-pose topics"),
    P("exact_tolerance_s", "double", 0.001, "Same grid point within this much bag time",
      unit="s", minimum=0.0),
    P("interpolation_tolerance_s", "double", 0.02, "Interpolate only between predictions this "
      "close to the measured stamp", unit="s", minimum=0.0),
    P("max_wait_s", "double", 5.0, "Give up on a measured sample after this much newer data",
      unit="s", positive=True),
    P("deployment_threshold_deg", "double", 5.0, "Deployed when fold 4-3 theta1 is this close "
      "to deployed", unit="deg", positive=True, maximum=180.0),
    P("deployed_theta1_deg", "double", 0.0, "Fold 4-3 theta1 of the deployed state", unit="deg",
      minimum=-180.0, maximum=180.0),
    P("window_margin_s", "double", 0.5, "The error window ends this long after deployment",
      unit="s", minimum=0.0),
    P("metrics_period_s", "double", 1.0, "Publish metrics every this much bag time", unit="s",
      positive=True),
    P("rerun_chunk_rows", "integer", 100, "Rows per entity per columnar Rerun send", minimum=1),
    P("flush_period_s", "double", 0.5, "Close a bag chunk, flush the .rrd and refresh the "
      "summary this often (wall time): a SIGKILL loses at most this much", unit="s",
      positive=True),
)


def settings_from(values: Mapping[str, Any]) -> SessionSettings:
    """The comparison session's settings (ns, rad) from checked parameter values (s, deg)."""
    return SessionSettings(
        tolerances=AlignTolerances(
            exact_ns=round(values["exact_tolerance_s"] * NS_PER_S),
            interpolation_ns=round(values["interpolation_tolerance_s"] * NS_PER_S),
            max_wait_ns=round(values["max_wait_s"] * NS_PER_S),
        ),
        metrics=MetricSettings(
            deployment_threshold_rad=math.radians(values["deployment_threshold_deg"]),
            deployed_theta1_rad=math.radians(values["deployed_theta1_deg"]),
            window_margin_s=values["window_margin_s"],
        ),
        subject=values["subject"],
        metrics_period_ns=round(values["metrics_period_s"] * NS_PER_S),
    )


def input_topics(subject: str) -> tuple[contract.TopicSpec, ...]:
    """The measured and predicted topics the comparator subscribes to (and records)."""
    return (
        *contract.measured_topics(subject),
        contract.MEASURED_HINGE_STATES,
        contract.RELEASE,
        *contract.predicted_panel_topics(subject),
        *contract.PREDICTED_TOPICS,
    )


LIVE_SOURCE = "live ROS graph"
"""The provenance source of a comparison whose ``source`` parameter is empty."""


def provenance_from(values: Mapping[str, Any]) -> Provenance:
    """What the outputs are made from: the ``source`` trial (its checksum and whether it is
    synthetic), the model file and the hinge set, this process's version and command line."""
    if values["source"]:
        return Provenance.of_trial(values["source"], values["model"], values["hinge_set"])
    return Provenance.of_process(
        source=LIVE_SOURCE, model=values["model"], hinge_set=values["hinge_set"]
    )


def recording_name(values: Mapping[str, Any], bag_path: Path) -> str:
    """The name of the comparison in Rerun and in its summary titles."""
    source = Path(values["source"]).name if values["source"] else ""
    return values["recording_name"] or source or bag_path.name


def output_paths(values: Mapping[str, Any]) -> tuple[Path, Path, Path]:
    """``(rrd, comparison bag, summary.json)``: each given path, else in ``output_dir``."""
    out = Path(values["output_dir"])
    return (
        Path(values["rrd_path"] or out / "comparison.rrd"),
        Path(values["bag_path"] or out / "comparison_bag"),
        Path(values["summary_path"] or out / "summary.json"),
    )


if __name__ == "__main__":
    print(markdown_table(PARAMETERS), end="")
