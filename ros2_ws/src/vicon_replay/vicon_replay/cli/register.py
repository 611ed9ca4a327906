"""``vicon_register``: register a rig's segment frames from a deployment trial, store it in the rig.

Examples::

    # Register from one deployment trial; the rig file gains its `registration` block:
    vicon_register trial_07/ --rig my_rig.yaml
    # ... and write the trial in the contract's layout, which every tool accepts unchanged:
    vicon_register trial_07/ --rig my_rig.yaml --write-bag trial_07_contract/
    # Convert a later trial of the same rig with the stored registration:
    vicon_register trial_08/ --rig my_rig.yaml --use-stored --write-bag trial_08_contract/

Prints the residuals (mm, deg) and the conditioning. Exit codes: 0 done; 2 unreadable rig
description or bag, or the bag's topics do not match the rig; 3 the motion does not determine
the registration, or the registered state is implausible; 4 the measured sector angle differs
from the model's by more than the tolerance (``--adopt-sector-angle`` stores the measured
value in the rig's model override). Every failure is one line naming what was expected.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import numpy as np
from origami_msgs_py import contract
from origami_msgs_py.bagio import BagError

from vicon_replay.plausibility import ImplausibleStateError
from vicon_replay.registration import RegistrationError
from vicon_replay.rig import RigError, load_rig
from vicon_replay.rig_bag import (
    SECTOR_ANGLE_TOLERANCE_DEG,
    SectorAngleMismatchError,
    convert_to_contract,
    register_rig,
)

PROG = "vicon_register"


def _parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog=PROG,
        description=(
            "Register each Vicon segment frame to its model panel frame from a deployment "
            "recording (fold axes by SARA, vertex by SCoRE, layout and sector angle), store "
            "the result in the rig description, optionally convert the bag to the contract."
        ),
    )
    parser.add_argument("bag", type=Path, help="a deployment trial recorded on the rig")
    parser.add_argument("--rig", type=Path, required=True, help="the rig description (YAML)")
    parser.add_argument(
        "--out", type=Path, help="where to write the registered rig (default: --rig, in place)"
    )
    parser.add_argument(
        "--write-bag", type=Path, metavar="DIR",
        help="also write the trial with model panel frames on /vicon/<subject>/P1..P4",
    )
    parser.add_argument(
        "--subject", default=contract.SUBJECT,
        help=f"subject of the converted bag's topics (default {contract.SUBJECT})",
    )
    parser.add_argument(
        "--use-stored", action="store_true",
        help="do not register: use the rig's stored registration (with --write-bag)",
    )
    parser.add_argument(
        "--adopt-sector-angle", action="store_true",
        help="store the measured sector angle as the rig's model override",
    )
    parser.add_argument(
        "--sector-angle-tolerance", type=float, default=SECTOR_ANGLE_TOLERANCE_DEG, metavar="DEG",
        help=f"largest accepted |measured - model| sector angle (deg, default "
        f"{SECTOR_ANGLE_TOLERANCE_DEG})",
    )
    return parser


def main(argv: list[str] | None = None) -> int:
    """Console-script entry point; returns the exit code."""
    args = _parser().parse_args(argv)
    try:
        rig = load_rig(args.rig)
        if args.use_stored:
            if rig.registration is None:
                raise RigError(f"{args.rig}: --use-stored, but the rig holds no registration")
            if args.write_bag is None:
                raise RigError("--use-stored does nothing without --write-bag")
        else:
            previous = rig.sector_angle_deg
            rig, states = register_rig(
                args.bag,
                rig,
                tool=PROG,
                adopt_sector_angle=args.adopt_sector_angle,
                sector_angle_tolerance_deg=args.sector_angle_tolerance,
            )
            assert rig.registration is not None
            for line in rig.registration.summary_lines():
                print(f"{PROG}: {line}")
            if rig.sector_angle_deg != previous:
                print(f"{PROG}: adopted the measured sector angle {rig.sector_angle_deg:.4f} deg")
            print(
                f"{PROG}: first frame: fold 4-3 theta1 "
                f"{np.degrees(states['fold_4_3/theta1']):.2f} deg, fold 2-1 "
                f"{np.degrees(states['fold_2_1/angle']):.2f} deg"
            )
            target = rig.save(args.out or args.rig)
            print(f"{PROG}: registration stored in {target}")
        if args.write_bag is not None:
            counts = convert_to_contract(args.bag, rig, args.write_bag, args.subject)
            listed = ", ".join(f"{t} {n}" for t, n in counts.items())
            print(f"{PROG}: wrote {args.write_bag} ({listed})")
    except (RigError, BagError, FileExistsError) as err:
        print(f"{PROG}: error: {err}", file=sys.stderr)
        return 2
    except SectorAngleMismatchError as err:
        print(f"{PROG}: error: {err}", file=sys.stderr)
        return 4
    except (RegistrationError, ImplausibleStateError) as err:
        print(f"{PROG}: error: cannot register: {err}", file=sys.stderr)
        return 3
    return 0


if __name__ == "__main__":
    sys.exit(main())
