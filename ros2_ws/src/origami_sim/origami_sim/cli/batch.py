"""``origami_batch``: one multibody deployment run without ROS; writes CSV + NPZ.

Examples::

    origami_batch --preset cup_down --duration 2 --out out/cup_down
    origami_batch --preset idealised --hinge-set published-A1-rad --constraint baumgarte \\
        --step 1e-5 --stop-at-deployment
    origami_batch --state fold_4_3/theta1=-178deg --variant 1dof --integrator adaptive --rtol 1e-9

Prints the assembly notes (and any stretch integrated again finer), the first-deployment time
and a closure-error summary; a diverging run writes what it has, names the time and state and
exits with status 2; a law past the integrable bound (the deg readings) is refused before the
first step with its energy figures (status 2); Ctrl-C writes what it has and exits with 130.
"""

from __future__ import annotations

import argparse
import errno
import sys
from collections.abc import Sequence
from pathlib import Path

import numpy as np
from origami_msgs_py.output_files import OutputError, check_writable, output_error, replacing
from origami_msgs_py.provenance import Provenance
from tqdm import tqdm

from origami_sim.hinges.registry import default_hinge_set, hinge_sets
from origami_sim.model.assembly import JOINT_NAMES
from origami_sim.model.prototype import load_model
from origami_sim.simulate import (
    STANDARD_GRAVITY,
    DivergenceError,
    SimOptions,
    Simulation,
    Trajectory,
)

_ANGLE_UNITS = {"deg": np.pi / 180.0, "rad": 1.0}
_LENGTH_UNITS = {"mm": 1e-3, "m": 1.0}
ANGLE_LIMIT_RAD = np.pi
"""Physical range of every joint angle: a fold cannot turn past +-180 deg."""
LENGTH_LIMIT_M = 0.05
"""Physical range of the tape-spring hinge displacements delta1..3 (+-50 mm: beyond it the
tape has left its clamp)."""


def parse_state(text: str) -> tuple[str, float]:
    """``NAME=VALUE[unit]`` -> (name, SI value).

    Angles take ``deg`` or ``rad``, displacements ``mm`` or ``m``; a bare number is SI (rad,
    m). A value outside the physical range (|angle| <= 180 deg, |delta| <= 50 mm) or a unit of
    the wrong kind is refused with one line naming the state, the value and the range.
    """
    name, sep, value = text.partition("=")
    name = name.strip()
    if not sep or name not in JOINT_NAMES:
        raise argparse.ArgumentTypeError(
            f"expected NAME=VALUE with NAME in {list(JOINT_NAMES)}, got {text!r}"
        )
    is_length = "delta" in name
    units, limit = (_LENGTH_UNITS, LENGTH_LIMIT_M) if is_length else (_ANGLE_UNITS, ANGLE_LIMIT_RAD)
    value = value.strip()
    number, unit = value, "m" if is_length else "rad"
    for suffix in ("deg", "rad", "mm", "m"):
        if value.endswith(suffix):
            number, unit = value[: -len(suffix)], suffix
            break
    if unit not in units:
        raise argparse.ArgumentTypeError(
            f"{name}: unit {unit!r} is not {'a length' if is_length else 'an angle'} unit "
            f"(use {' or '.join(units)})"
        )
    try:
        si = float(number) * units[unit]
    except ValueError as exc:
        raise argparse.ArgumentTypeError(
            f"bad value in {text!r} (a number, then {' or '.join(units)})"
        ) from exc
    if not np.isfinite(si) or abs(si) > limit + 1e-12:
        shown = "50 mm" if is_length else "180 deg"
        hint = "" if value != number else f"; a bare number is {unit}: did you mean {number}deg?"
        if is_length and value == number:
            hint = f"; a bare number is m: did you mean {number}mm?"
        raise argparse.ArgumentTypeError(
            f"{name}={value}: outside the physical range +-{shown}{hint}"
        )
    return name, si


def build_parser() -> argparse.ArgumentParser:
    """The argument parser (every number names its unit)."""
    p = argparse.ArgumentParser(
        prog="origami_batch",
        description="Run the origami multibody deployment model once (no ROS) and write the "
        "trajectory, sampled at the output rate, as CSV and NPZ (SI units; CSV column names "
        "carry their units).",
        formatter_class=argparse.ArgumentDefaultsHelpFormatter,
    )
    p.add_argument(
        "--model", type=Path, default=None, help="model file (YAML); default: the shipped prototype"
    )
    p.add_argument(
        "--alpha-deg", type=float, default=None, help="override the sector angle alpha (deg)"
    )
    start = p.add_mutually_exclusive_group()
    start.add_argument(
        "--preset",
        default=None,
        help="initial-state preset of the model file (idealised, cup_up, cup_down); default cup_down",
    )
    start.add_argument(
        "--state",
        type=parse_state,
        action="append",
        default=None,
        metavar="NAME=VALUE",
        help="initial joint coordinate, repeatable, e.g. fold_4_3/theta1=-179deg "
        "(angles deg|rad, displacements mm|m, default SI; |angle| <= 180 deg, "
        "|delta| <= 50 mm); fold_4_3/theta1 is required and held",
    )
    p.add_argument(
        "--variant",
        choices=("1dof", "4dof"),
        default=None,
        help="multibody variant (default: the preset's, or 4dof)",
    )
    p.add_argument(
        "--hinge-set",
        default=None,
        help=f"fold 4-3 hinge law: a set name ({', '.join(hinge_sets())}) or a coefficient "
        f"file; default {default_hinge_set()}",
    )
    p.add_argument(
        "--constraint",
        choices=("projection", "baumgarte"),
        default="projection",
        help="loop closure: drift-free projection or Baumgarte stabilization",
    )
    p.add_argument(
        "--baumgarte-alpha", type=float, default=20.0, help="Baumgarte velocity gain alpha (1/s)"
    )
    p.add_argument(
        "--baumgarte-beta", type=float, default=20.0, help="Baumgarte position gain beta (1/s)"
    )
    p.add_argument(
        "--integrator",
        choices=("rk4", "adaptive"),
        default="rk4",
        help="fixed-step RK4 or adaptive Dormand-Prince 5(4)",
    )
    p.add_argument("--step", type=float, default=1e-4, help="RK4 step / adaptive initial step (s)")
    p.add_argument("--rtol", type=float, default=1e-8, help="adaptive relative tolerance (-)")
    p.add_argument(
        "--atol", type=float, default=1e-10, help="adaptive absolute tolerance (SI state units)"
    )
    p.add_argument(
        "--gravity",
        type=float,
        nargs=3,
        default=None,
        metavar=("GX", "GY", "GZ"),
        help="gravity vector in world (m/s^2); default none (free-floating)",
    )
    p.add_argument(
        "--gravity-down",
        action="store_true",
        help=f"gravity {STANDARD_GRAVITY} m/s^2 along world -z",
    )
    p.add_argument(
        "--offload-lines",
        type=float,
        default=None,
        metavar="LENGTH_M",
        help="gravity-offload lines of this length (m, rig: 1.83) from each panel CoM",
    )
    p.add_argument("--duration", type=float, default=2.0, help="simulated time (s)")
    p.add_argument(
        "--stop-at-deployment", action="store_true", help="stop at the first full deployment"
    )
    p.add_argument(
        "--deploy-threshold-deg",
        type=float,
        default=1.0,
        help="|theta1| of fold 4-3 below which the structure counts as deployed (deg)",
    )
    p.add_argument("--output-rate", type=float, default=100.0, help="output sample rate (Hz)")
    p.add_argument(
        "--allow-implausible-law",
        action="store_true",
        help="try a fold 4-3 law past the integrable energy bound (the deg readings), which "
        "is otherwise refused before the first step",
    )
    p.add_argument(
        "--out",
        type=Path,
        default=Path("origami_run"),
        help="output path stem: writes <out>.csv and <out>.npz",
    )
    p.add_argument("--no-progress", action="store_true", help="no progress bar")
    p.add_argument("--force", action="store_true", help="replace existing <out>.csv and <out>.npz")
    return p


def _options(args: argparse.Namespace) -> SimOptions:
    gravity = args.gravity
    if args.gravity_down:
        gravity = [0.0, 0.0, -STANDARD_GRAVITY]
    return SimOptions(
        constraint=args.constraint,
        baumgarte_alpha=args.baumgarte_alpha,
        baumgarte_beta=args.baumgarte_beta,
        integrator=args.integrator,
        step=args.step,
        rtol=args.rtol,
        atol=args.atol,
        gravity=gravity,
        offload_line_length=args.offload_lines,
        duration=args.duration,
        stop_at_deployment=args.stop_at_deployment,
        deploy_threshold=float(np.radians(args.deploy_threshold_deg)),
        output_rate=args.output_rate,
        allow_implausible_law=args.allow_implausible_law,
    )


def _outputs(out: Path) -> tuple[Path, Path]:
    return out.with_suffix(".csv"), out.with_suffix(".npz")


def _write(
    traj: Trajectory, out: Path, force: bool, provenance: Provenance
) -> tuple[Path, Path]:
    """Both files through the output policy (atomic; replaced only with ``force``)."""
    csv_path, npz_path = _outputs(out)
    with replacing(csv_path, force) as tmp:
        traj.to_csv(tmp, provenance)
    with replacing(npz_path, force) as tmp:
        traj.to_npz(tmp, provenance)
    return csv_path, npz_path


def _summary(traj: Trajectory) -> str:
    c = traj.closure_summary()
    e = traj.total_energy
    dep = "not reached" if traj.deployment_time is None else f"{traj.deployment_time:.4f} s"
    drift = float(np.max(np.abs(e - e[0]))) if len(e) else float("nan")
    return (
        f"first deployment: {dep}\n"
        f"closure error: max gap {c['max_gap_m']:.3e} m, max gap rate {c['max_gap_rate_m_per_s']:.3e} m/s, "
        f"max misalignment {c['max_rotation_rad']:.3e} rad\n"
        f"energy: peak kinetic {np.max(traj.samples.kinetic):.4g} J, max |E - E0| {drift:.3e} J"
    )


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of ``origami_batch``."""
    args = build_parser().parse_args(argv)
    try:
        check_writable(list(_outputs(args.out)), args.force)  # before the whole simulation
        overrides = {} if args.alpha_deg is None else {"alpha": float(np.radians(args.alpha_deg))}
        model = load_model(args.model, **overrides)
        opts = _options(args)
        if args.state:
            sim = Simulation.from_hinge_states(
                dict(args.state), args.variant or "4dof", args.hinge_set, opts, model=model
            )
        else:
            sim = Simulation.from_preset(
                args.preset or "cup_down", args.hinge_set, args.variant, opts, model=model
            )
    except OSError as exc:  # a model file that cannot be read, or a disk full already
        full = exc.errno in (errno.ENOSPC, errno.EFBIG, errno.EDQUOT, errno.EROFS)
        message = output_error(exc.filename or args.out, exc) if full else exc
        print(f"origami_batch: error: {message}", file=sys.stderr)
        return 2
    except (ValueError, OutputError) as exc:  # ModelFileError, HingeFileError, bad options
        print(f"origami_batch: error: {exc}", file=sys.stderr)
        return 2
    except (KeyError, TypeError, IndexError, AttributeError) as exc:
        # A model file that load_model accepted but whose presets or variants do not fit the
        # asked simulation: still the user's input, so a one-line error, not a traceback.
        reason = " ".join(str(exc).split()) or "no detail"
        print(f"origami_batch: error: {args.model or 'model'}: {type(exc).__name__}: {reason}",
              file=sys.stderr)
        return 2
    for note in sim.notes:
        print(f"note: {note}")
    printed = len(sim.notes)
    chunk = 0.05
    status = 0
    with tqdm(
        total=round(opts.duration, 6),
        unit="sim s",
        disable=True if args.no_progress else None,  # None: only on a terminal
        file=sys.stderr,
        bar_format="{l_bar}{bar}| {n:.2f}/{total:.2f} sim s [{elapsed}<{remaining}]",
    ) as bar:
        try:
            while sim.t < opts.duration - 1e-9 and not sim.stopped:
                before = sim.t
                sim.advance_to(min(opts.duration, sim.t + chunk))
                bar.update(sim.t - before)
                if sim.t == before and not sim.stopped:
                    break
        except DivergenceError as exc:
            print(f"origami_batch: {exc}", file=sys.stderr)
            status = 2
        except KeyboardInterrupt:
            print(
                f"origami_batch: interrupted at t = {sim.t:.3f} s; writing what was computed",
                file=sys.stderr,
            )
            status = 130
    for note in sim.notes[printed:]:  # refinements made on the way
        print(f"note: {note}")
    traj = sim.trajectory()
    provenance = Provenance.of_process(
        source="initial state " + (", ".join(f"{n}={v:.6g}" for n, v in args.state))
        if args.state
        else f"preset {args.preset or 'cup_down'}",
        data="synthetic",
        model=str(model.source),
        hinge_set=args.hinge_set or f"{default_hinge_set()} (default)",
    )
    try:
        csv_path, npz_path = _write(traj, args.out, args.force, provenance)
    except OutputError as exc:
        print(f"origami_batch: error: {exc}", file=sys.stderr)
        return 2
    print(_summary(traj))
    print(f"wrote {csv_path} and {npz_path} ({len(traj)} samples at {opts.output_rate:g} Hz)")
    return status


if __name__ == "__main__":
    sys.exit(main())
