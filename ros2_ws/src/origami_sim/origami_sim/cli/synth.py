"""``origami_synth``: write the SYNTHETIC deployment campaign (bags, truth files, README).

Examples::

    origami_synth --out bags --trials 3 --seed 20200211   # the shipped sample bags
    origami_synth --full --out /tmp/campaign              # the full 15 + 15 campaign
    origami_synth --out /tmp/one --trial cup_up_07        # one trial of the campaign
    origami_synth --out /tmp/lab --trial cup_down_01 --subjects per_panel \
        --segment-frames centroid --mirror --sector-angle 55 --message tf   # another lab's rig

A progress bar counting the trials goes to stderr when it is a terminal (``--no-progress``:
none).
"""

from __future__ import annotations

import argparse
import sys
from dataclasses import replace
from pathlib import Path

from origami_msgs_py.output_files import OutputError, check_writable, output_error
from tqdm import tqdm

from origami_sim.synthetic.generator import DEFAULT_SEED, FULL_TRIALS, generate_campaign
from origami_sim.synthetic.rigs import MESSAGES, SEGMENT_FRAMES, SUBJECTS, RigVariant
from origami_sim.synthetic.trials import ORIENTATIONS, CampaignDesign


def _parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="origami_synth",
        description=(
            "Generate a SYNTHETIC cup-up / cup-down deployment campaign as Vicon-like rosbag2 "
            "bags with machine-readable truth (every bag is labelled synthetic)."
        ),
    )
    parser.add_argument("--out", type=Path, required=True, help="output directory")
    parser.add_argument(
        "--seed", type=int, default=DEFAULT_SEED, help=f"campaign seed (default {DEFAULT_SEED})"
    )
    group = parser.add_mutually_exclusive_group()
    group.add_argument("--trials", type=int, default=3, help="trials per orientation (default 3)")
    group.add_argument(
        "--full", action="store_true", help=f"the full campaign: {FULL_TRIALS} per orientation"
    )
    group.add_argument("--trial", help="only this trial, e.g. cup_up_07")
    parser.add_argument(
        "--force", action="store_true", help="replace existing synthetic trial directories"
    )
    parser.add_argument(
        "--no-progress", action="store_true", help="no progress bar (default: on a terminal)"
    )
    rig = parser.add_argument_group(
        "recording as another rig", "the truth file then holds the true segment transforms"
    )
    rig.add_argument(
        "--subjects", choices=SUBJECTS, default="single",
        help="single: /vicon/origami/P1..P4; per_panel: /vicon/panel1/panel1 ... (Tracker style)",
    )
    rig.add_argument(
        "--segment-frames", choices=SEGMENT_FRAMES, default="model",
        help="model: the model's panel frames; centroid: origin at the markers' centroid, axes "
        "along world at the first frame (Tracker's default)",
    )
    rig.add_argument(
        "--mirror", action="store_true", help="a prototype built in the mirror-image layout"
    )
    rig.add_argument(
        "--sector-angle", type=float, metavar="DEG", help="the prototype's sector angle (deg)"
    )
    rig.add_argument(
        "--message", choices=MESSAGES, default="transform",
        help="transform: TransformStamped (vicon_bridge); tf: /tf TFMessage; pose: PoseStamped "
        "(vrpn_mocap)",
    )
    rig.add_argument(
        "--deployment-duration", type=float, metavar="S",
        help="recorded time after the release (s), default the campaign design's",
    )
    return parser


def main(argv: list[str] | None = None) -> int:
    """Console-script entry point; returns the process exit code."""
    args = _parser().parse_args(argv)
    n = FULL_TRIALS if args.full else args.trials
    try:
        check_writable([args.out / "README.md"], overwrite=True)  # --out takes files, first
        variant = RigVariant(
            subjects=args.subjects,
            segment_frames=args.segment_frames,
            mirror=args.mirror,
            sector_angle_deg=args.sector_angle,
            message=args.message,
        )
        design = CampaignDesign()
        if args.deployment_duration is not None:
            if not args.deployment_duration > 0.0:
                raise ValueError(f"--deployment-duration must be > 0, got {args.deployment_duration}")
            design = replace(design, deployment_duration_s=args.deployment_duration)
        with tqdm(
            total=1 if args.trial else n * len(ORIENTATIONS),
            desc="origami_synth",
            unit="trial",
            file=sys.stderr,
            disable=True if args.no_progress else None,  # None: only on a terminal
        ) as bar:

            started: list[str] = []

            def progress(trial: str) -> None:  # called as each trial starts
                if started:  # the previous trial is done
                    bar.update()
                started.append(trial)
                bar.set_postfix_str(trial)

            paths = generate_campaign(
                args.out,
                seed=args.seed,
                trials_per_orientation=n,
                only=args.trial,
                overwrite=args.force,
                progress=progress,
                variant=None if variant.is_default else variant,
                design=design,
            )
            bar.update(bar.total - bar.n)
    except (FileExistsError, FileNotFoundError, ValueError, OutputError) as err:
        print(f"origami_synth: error: {err}", file=sys.stderr)
        return 2
    except OSError as err:  # a full disk, an unwritable --out: one line
        print(f"origami_synth: error: {output_error(args.out, err)}", file=sys.stderr)
        return 2
    size = sum(f.stat().st_size for p in paths for f in p.rglob("*") if f.is_file())
    print(f"origami_synth: wrote {len(paths)} SYNTHETIC trials ({size / 1e6:.2f} MB) to {args.out}")
    print(f"origami_synth: README at {args.out / 'README.md'}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
