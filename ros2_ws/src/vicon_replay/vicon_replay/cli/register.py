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
from dataclasses import replace
from datetime import UTC, datetime
from pathlib import Path

import numpy as np
from origami_msgs_py import contract
from origami_msgs_py.bagio import BagError
from origami_sim.model.hinge_states import hinge_states_from_panel_poses

from vicon_replay.plausibility import ImplausibleStateError, check_frame, check_release_state
from vicon_replay.registration import (
    Registration,
    RegistrationError,
    SegmentTrack,
    apply,
    register_segments,
)
from vicon_replay.rig import Rig, RigError, load_rig
from vicon_replay.rig_bag import convert_to_contract, read_segment_tracks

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
        "--sector-angle-tolerance", type=float, default=0.5, metavar="DEG",
        help="largest accepted |measured - model| sector angle (deg, default 0.5)",
    )
    return parser


def _first_frame(tracks: dict[str, SegmentTrack]) -> dict[str, tuple[np.ndarray, np.ndarray]]:
    """The segment poses of the first stamp every panel has."""
    common = None
    for track in tracks.values():
        common = track.stamps_ns if common is None else np.intersect1d(common, track.stamps_ns)
    if common is None or common.size == 0:
        raise RegistrationError("no frame holds all four panels")
    out = {}
    for panel, track in tracks.items():
        k = int(np.searchsorted(track.stamps_ns, common[0]))
        out[panel] = (track.rotations[k], track.translations[k])
    return out


def check_registered_start(
    rig: Rig, registration: Registration, tracks: dict[str, SegmentTrack]
) -> dict[str, float]:
    """Hinge states of the first complete frame through ``registration``, checked plausible.

    Raises:
        ImplausibleStateError: panels not adjacent, offsets off the model, not folded.
    """
    model = rig.load_model()
    poses = {
        p: apply(registration.transforms[p], registration.mirrored, R, t)
        for p, (R, t) in _first_frame(tracks).items()
    }
    check_frame(model, poses, rig.variant)
    states = hinge_states_from_panel_poses(model, poses, rig.variant)
    check_release_state(model, states, rig.variant)
    return states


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
            tracks = read_segment_tracks(args.bag, rig)
            model = rig.load_model()
            registration = register_segments(
                tracks, model, reference_points=rig.reference_points()
            )
            registration = replace(
                registration,
                provenance={
                        "bag": str(args.bag.resolve()),
                        "tool": PROG,
                        "created_utc": datetime.now(UTC).isoformat(timespec="seconds"),
                    "method": "SARA fold axes, SCoRE vertex, Miura rest (Ehrig 2006/2007)",
                },
            )
            for line in registration.summary_lines():
                print(f"{PROG}: {line}")
            measured = float(np.degrees(registration.sector_angle_rad))
            nominal = float(np.degrees(model.alpha))
            if abs(measured - nominal) > args.sector_angle_tolerance:
                if not args.adopt_sector_angle:
                    print(
                        f"{PROG}: error: sector angle measured {measured:.3f} deg, model "
                        f"{nominal:.3f} deg (tolerance {args.sector_angle_tolerance} deg): pass "
                        "--adopt-sector-angle to store the measured one, or fix the model file",
                        file=sys.stderr,
                    )
                    return 4
                rig = replace(rig, sector_angle_deg=round(measured, 4))
                print(f"{PROG}: adopted the measured sector angle {measured:.4f} deg")
            rig = rig.with_registration(registration)
            states = check_registered_start(rig, registration, tracks)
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
    except (RegistrationError, ImplausibleStateError) as err:
        print(f"{PROG}: error: cannot register: {err}", file=sys.stderr)
        return 3
    return 0


if __name__ == "__main__":
    sys.exit(main())
