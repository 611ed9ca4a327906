"""``origami_synth``: write the SYNTHETIC deployment campaign (bags, truth files, README).

Examples::

    origami_synth --out bags --trials 3 --seed 20200211   # the shipped sample bags
    origami_synth --full --out /tmp/campaign              # the full 15 + 15 campaign
    origami_synth --out /tmp/one --trial cup_up_07        # one trial of the campaign
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from origami_msgs_py.output_files import OutputError, check_writable, output_error

from origami_sim.synthetic.campaign import DEFAULT_SEED, FULL_TRIALS, generate_campaign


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
    return parser


def main(argv: list[str] | None = None) -> int:
    """Console-script entry point; returns the process exit code."""
    args = _parser().parse_args(argv)
    n = FULL_TRIALS if args.full else args.trials
    try:
        check_writable([args.out / "README.md"], overwrite=True)  # --out takes files, first
        paths = generate_campaign(
            args.out,
            seed=args.seed,
            trials_per_orientation=n,
            only=args.trial,
            overwrite=args.force,
            progress=lambda trial: print(f"origami_synth: {trial} ...", flush=True),
        )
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
