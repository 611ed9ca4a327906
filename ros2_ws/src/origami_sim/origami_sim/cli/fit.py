"""``hinge_fit``: fit Eq. 5 / Eq. 4 hinge laws to your own torque data (CSV) and export them.

The CSV headers declare units: ``theta1 [deg], theta2 [deg], delta2 [mm], delta3 [mm],
M01 [N*mm], M02 [N*mm], N02 [N], N03 [N]`` (+ optional ``weight``). M01 is fitted with Eq. 5
(piecewise in theta1, buffer ``--eps``), every other load with Eq. 4. Outputs in ``--out``:
``<name>.yaml`` (load it in the simulator with ``hinge_set:=<that path>``) and PNG plots.

Examples::

    hinge_fit bench.csv --out fits/ --name my-tape --eq5-drop a4
    hinge_fit fea.csv --out fits/ --eq4-states theta1,theta2,delta2,delta3 --loss soft_l1 \
        --f-scale 5
"""

import argparse
import sys
from pathlib import Path

from origami_msgs_py.output_files import OutputError, check_writable, output_error

from origami_sim.fitting.hinge_csv import HingeDataError, read_hinge_csv
from origami_sim.fitting.linear_fit import LOSSES, FitError
from origami_sim.fitting.pipeline import DEFAULT_SIGN_MAP, FitOptions, run_fit


def _names(text: str) -> tuple[str, ...]:
    return tuple(t.strip() for t in text.split(",") if t.strip())


def _sign_map(items: list[str]) -> dict[str, int]:
    out = dict(DEFAULT_SIGN_MAP)
    for item in items:
        key, _, value = item.partition("=")
        if key not in out or value not in ("1", "+1", "-1"):
            raise argparse.ArgumentTypeError(f"bad --sign {item!r}: use e.g. theta1=-1")
        out[key] = int(value)
    return out


def _parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(prog="hinge_fit", description=__doc__.split("\n\n")[0],
                                formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("csv", type=Path, help="hinge data with unit-declaring headers")
    p.add_argument("--out", type=Path, required=True, help="output directory")
    p.add_argument("--name", default="fitted-hinge", help="name of the coefficient set")
    p.add_argument("--eps", type=float, default=1e-3,
                   help="Eq. 5 buffer in the data's angle unit (default 0.001)")
    p.add_argument("--eq5-drop", type=_names, default=(), help="Eq. 5 terms to drop, e.g. a4")
    p.add_argument("--eq4-states", type=_names, default=None,
                   help="states whose Eq. 4 terms are kept (default: the state columns given)")
    p.add_argument("--eq4-drop", type=_names, default=(), help="Eq. 4 terms to drop, e.g. b33")
    p.add_argument("--loss", choices=LOSSES, default="linear", help="robust loss (default linear)")
    p.add_argument("--f-scale", type=float, default=1.0,
                   help="robust-loss residual scale, in the load's units (default 1)")
    p.add_argument("--no-weights", action="store_true", help="ignore the weight column")
    p.add_argument("--sign", action="append", default=[], metavar="STATE=±1",
                   help="table state = sign × hinge state (default theta1=-1, others +1)")
    p.add_argument("--load-sign", type=int, choices=(1, -1), default=1,
                   help="table load = sign × load on the outbound body (default 1)")
    p.add_argument("--no-plots", action="store_true", help="skip the PNG plots")
    p.add_argument("--force", action="store_true",
                   help="replace an existing coefficient file and plots of this --name")
    return p


def _check_outputs(out: Path, name: str, force: bool) -> None:
    """Refuse (before fitting) to replace this ``name``'s coefficient file or plots without
    ``force``, and an ``out`` folder that does not take new files."""
    check_writable([out / f"{name}.yaml", *sorted(out.glob(f"{name}_*.png"))], force)


def main(argv: list[str] | None = None) -> int:
    """Console-script entry point; returns the process exit code."""
    parser = _parser()
    args = parser.parse_args(argv)
    try:
        options = FitOptions(
            name=args.name, eps=args.eps, eq5_drop=args.eq5_drop, eq4_states=args.eq4_states,
            eq4_drop=args.eq4_drop, loss=args.loss, f_scale=args.f_scale,
            use_weights=not args.no_weights, sign_map=_sign_map(args.sign),
            load_sign=args.load_sign, plots=not args.no_plots,
        )
        table = read_hinge_csv(args.csv)
        _check_outputs(args.out, args.name, args.force)
        try:
            report = run_fit(table, args.out, options)
        except OSError as exc:  # a full disk or an unwritable folder while writing
            raise output_error(args.out, exc) from exc
    except (argparse.ArgumentTypeError, HingeDataError, FitError, OutputError) as err:
        print(f"hinge_fit: error: {err}", file=sys.stderr)
        return 2
    except ValueError as err:  # numpy's LinAlgError, scipy's refusals: the data defeat the fit
        reason = " ".join(str(err).split()) or "no detail"
        print(f"hinge_fit: error: {args.csv}: the fit failed on these data "
              f"({type(err).__name__}: {reason})", file=sys.stderr)
        return 2
    print(f"{'load':5} {'law':15} {'points':>7} {'coefs':>6} {'R^2':>10} {'RMSE':>12}")
    for load, law, n, p, r2, rmse in report.rows():
        print(f"{load:5} {law:15} {n:7d} {p:6d} {r2:10.6f} {rmse:12.5g}")
    if report.eq5 is not None:
        for note in report.eq5.notes:
            print(f"note: {note}")
    print(f"coefficients: {report.coefficient_file}")
    for path in report.plots:
        print(f"plot: {path}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
