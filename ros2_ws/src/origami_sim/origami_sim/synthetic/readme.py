"""``bags/README.md``: what the synthetic trials are, how they were made, and their truth.

Rendered from the trial directories' truth files and the campaign designs, so the README and
the data cannot disagree. Angles are shown in degrees and lengths in mm here (a human edge);
the truth files keep SI.
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

from origami_sim.synthetic.recording import RecordingDesign
from origami_sim.synthetic.trials import CampaignDesign, Scatter


def _fmt(value: Any, angle: bool = False) -> str:
    """A design value as text; ``angle`` values (rad) also in degrees."""
    if isinstance(value, Scatter):
        text = f"N({value.mean:.6g}, {value.sd:.3g}) clipped to [{value.low:.6g}, {value.high:.6g}]"
        if angle:
            d = [math.degrees(v) for v in (value.mean, value.sd, value.low, value.high)]
            text += f" rad = N({d[0]:.4g}, {d[1]:.3g}) clipped to [{d[2]:.4g}, {d[3]:.4g}] deg"
        return text
    if isinstance(value, dict):
        return "; ".join(f"{k}: {_fmt(v, angle)}" for k, v in value.items())
    if isinstance(value, tuple):
        return "(" + ", ".join(_fmt(v) for v in value) + ")"
    if isinstance(value, float):
        return f"{value:.6g} rad = {math.degrees(value):.4g} deg" if angle else f"{value:.6g}"
    return str(value)


def _design_rows(design: CampaignDesign | RecordingDesign) -> list[str]:
    rows = []
    for name, why in design.doc.items():
        angle = name.endswith("_rad") and not name.endswith("_per_rad")
        rows.append(f"| `{name}` | {_fmt(getattr(design, name), angle)} | {why} |")
    return rows


def _dir_size(path: Path) -> int:
    return sum(f.stat().st_size for f in path.rglob("*") if f.is_file())


def _trial_row(path: Path, truth: dict[str, Any]) -> str:
    p = truth["parameters"]
    d = truth["derived"]
    plan = truth["recording"]["plan"]
    deploy = d["deployment_time_s"]
    deploy_text = f"{deploy:.3f}" if deploy is not None else "not reached"
    captured = round(p["duration_s"] * p["frame_rate_hz"])
    return (
        f"| `{p['trial_id']}` | {p['orientation']} | {math.degrees(p['initial_fold_rad']):.2f} | "
        f"{p['tape_stiffness_scale']:.3f} | {p['fold_4_3_damping_n_m_s_per_rad'] * 1e3:.2f} | "
        f"{p['kapton_damping_n_m_s_per_rad'] * 1e3:.2f} | {p['offload_line_length_m']:.3f} | "
        f"{p['release_time_s']:.3f} | "
        f"{deploy_text} | {truth['recording']['frames_recorded']}/{captured} | "
        f"{len(plan['dropped_frames'])} | {len(plan['occlusions'])} | "
        f"{_dir_size(path) / 1024:.0f} | `{p['trial_seed']}` |"
    )


CALIBRATION_SECTION = [
    '## What a calibration can recover (`origami_calibrate`)',
    '',
    "The truth uses the same kinds of terms as the calibration's parameter catalogue",
    '(`origami_twin.calibration.parameters`), so these have a truth to recover (the benchmark',
    '`benchmarks/calibration.py` and `truth_check` in `origami_twin.calibration.run` score them):',
    '',
    '| calibrated parameter | truth in `truth.yaml` `parameters` | scope of the truth |',
    '|---|---|---|',
    '| `tape_modulus_scale` | `tape_stiffness_scale` | per trial |',
    '| `tape_peak_to_steady` | `tape_peak_to_steady` | campaign |',
    '| `tape_prebuckling_scale` | no key: exactly 1 (the truth tape laws carry no '
    '`linear_stiffness`, so their pre-buckling stiffness is the default E I / L of their '
    'scaled modulus) | campaign |',
    '| `preload_onset`, `preload_stiffness` | `closure_preload_from_rad`, '
    '`closure_preload_stiffness_n_m_per_rad` | campaign |',
    '| `damping_4_3`, `damping_kapton` | `fold_4_3_damping_n_m_s_per_rad`, '
    '`kapton_damping_n_m_s_per_rad` (one value for the three Kapton folds) | per trial |',
    '| `stop_angle`, `stop_stiffness`, `stop_damping` | `stop_angle_rad`, '
    '`stop_stiffness_n_m_per_rad`, `stop_damping_n_m_s_per_rad` | campaign |',
    '| `offload_line_length` (gravity on) | `offload_line_length_m` | per trial (the '
    'catalogue estimates it shared unless listed per trial) |',
    '| `initial_fold` | `initial_fold_rad` | per trial |',
    '| `release_offset` | `start_stamp_ns + release_time_s` minus the detected release | '
    'per trial |',
    '',
    'Whether a parameter with a truth is *identifiable* from a trial is another question, '
    'which the',
    'calibration answers per fit (it names those it cannot determine instead of giving a sigma):',
    "the stop's stiffness and damping only act once fold 4-3 reaches the stop, the preload "
    'only in',
    'the first degrees of a start closer than its onset (the cup-up starts at about 177 deg are',
    "more open than the truth's 175 deg onset only by their scatter), the offload lines "
    'barely act',
    'within a deployment of under a second.',
    '',
    'Not calibrated, and so nothing to recover: the gravity (`gravity_m_per_s2`) is the '
    "rig's known",
    "value, read from the trial's rig description (here `truth.yaml`) and held; a bag "
    'without one is',
    'fitted free-floating. The rig position and heading are not parameters either: every '
    'trial starts',
    "from P4's measured pose at the release.",
    '',
    'These have NO truth: the alternative monotone moment law `spline_moment_<k>` (the '
    'truth is the',
    'tape law; a spline fit can only be judged by its residuals and predictions).',
    "",
]
"""The README section that says which calibrated parameters have a truth (bags/README.md)."""


def render(
    trials: list[tuple[Path, dict[str, Any]]],
    *,
    campaign_seed: int,
    ship_command: str,
    full_command: str,
    default_trial: str,
    campaign: CampaignDesign,
    recording: RecordingDesign,
) -> str:
    """The README text for the trial directories ``trials`` (path, truth file contents)."""
    total = sum(_dir_size(path) for path, _ in trials)
    model = trials[0][1]["truth_model"]
    threshold = math.degrees(trials[0][1]["derived"]["deployment_threshold_rad"])
    out = [
        "# Sample bags: a SYNTHETIC deployment campaign",
        "",
        "**Every bag in this folder is synthetic.** None of it was measured: the test data of the",
        "published prototype is not public, so these trials were generated by a script from a",
        "known truth model, to be replayed by the twin and to test it against known answers.",
        "Each bag says so itself: its `metadata.yaml` carries `custom_data` with",
        "`synthetic: 'true'`, the generator, the seeds and the whole truth as JSON, and each",
        "trial directory holds a machine-readable `truth.yaml`.",
        "",
        "## How they were made",
        "",
        f"- Script: `origami_synth` (module `origami_sim.cli.synth`, library "
        f"`origami_sim/synthetic/`), campaign seed **{campaign_seed}**.",
        f"- These {len(trials)} trials: `{ship_command}` (add `--force` to replace existing "
        "trial directories; `tests/test_synthetic_bags.py` fails when the shipped bags are no "
        "longer what the generator makes).",
        f"- The full 15 + 15 campaign (the shipped trials are its first ones, identical): `{full_command}`",
        "- Each trial's seed is derived from (campaign seed, orientation, trial number), so one",
        "  trial regenerates alone with `origami_synth --out <dir> --seed <campaign seed> "
        "--trial <trial id>`.",
        f"- Default bag for `make demo`: **`bags/{default_trial}`**.",
        f"- Total size of this folder's trials: {total / 1e6:.2f} MB.",
        "",
        "## What a bag holds",
        "",
        "Exactly what a Vicon driver (vicon_bridge layout) records, per the topic contract",
        "(`origami_msgs_py.contract`): `geometry_msgs/TransformStamped` on `/vicon/origami/P1..P4`",
        "(metres, frame `world`, child `vicon/origami/P<i>`) and `visualization_msgs/MarkerArray` on",
        "`/vicon/markers` (labels `origami:P1_1` ..., 14 mm spheres), at 100 Hz, mcap storage,",
        "rosbag2 metadata v9. Each recording starts with a clamped static segment, then the",
        "clamp is released and the structure deploys and settles. Occluded markers are missing",
        "from their frame's MarkerArray (never zeros); a panel with fewer than three visible",
        "markers has no pose in that frame; a dropped frame is missing from every topic.",
        "",
        "Markers: four 14 mm targets per panel (`origami:P<i>_1..4`), each on the line from the",
        "panel outline's centroid to one of its corners at a different fraction of the way",
        "(an asymmetric pattern per panel), standing on the panel's +z face (half the panel",
        "thickness + 1 mm base + 7 mm radius above the mid-plane). Their panel-frame positions",
        "are in each `truth.yaml` (`recording.marker_positions_in_panel_m`). Collisions of",
        "targets with neighbouring panels in the folded stack are not modelled.",
        "",
        "## The truth model (deliberately not the twin's default configuration)",
        "",
        f"Truth model: **{model['name']}**. {model['description']}",
        "",
    ]
    out += [f"- {key}: {value}" for key, value in model["settings"].items()]
    out += [
        "",
        "So replaying a trial through the twin's default model gives honest, non-zero residuals.",
        "",
        "## Campaign design (every choice, SI units)",
        "",
        "| parameter | value | why |",
        "|---|---|---|",
        *_design_rows(campaign),
        "",
        "## Recording emulator (SI units)",
        "",
        "| parameter | value | why |",
        "|---|---|---|",
        *_design_rows(recording),
        "",
        "## Truth parameters of each trial",
        "",
        f"Deployment time: first instant after release at which the truth fold 4-3 angle comes "
        f"within {threshold:.1f} deg of deployed. Damping in N·mm·s/rad. Frames: recorded / "
        "captured (the difference are dropped frames).",
        "",
        "| trial | orientation | initial fold 4-3 (deg) | tape stiffness scale | damping 4-3 "
        "| damping Kapton | offload lines (m) | release (s) | deployment time (s) "
        "| frames | dropped | occlusions | size (kB) | trial seed |",
        "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|",
        *(_trial_row(path, truth) for path, truth in trials),
        "",
        "Stamps: each trial's header stamps lie on an exact 10 ms grid from its start stamp",
        "(see `truth.yaml`, `parameters.start_stamp_ns`); log times trail them by the transport",
        "latency. The release instant is `start_stamp_ns + release_time_s`.",
        "",
        *CALIBRATION_SECTION,
    ]
    return "\n".join(out)
