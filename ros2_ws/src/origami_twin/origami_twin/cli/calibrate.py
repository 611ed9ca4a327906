"""``origami_calibrate``: identify the hinges, damping and lab loads from deployment-test bags.

Examples::

    origami_calibrate bags/cup_down_01 bags/cup_up_01 --out fits
    origami_calibrate bags/* --out fits --validate loo transfer --mcmc
    origami_calibrate bags/cup_down_01 --parameters my_params.yaml --window 0.8 --out fits
    origami_calibrate bags/* --out fits --workers 2              # a local Dask cluster
    origami_calibrate bags/* --out fits --scheduler tcp://head:8786  # an existing one

Writes ``<out>/calibrated.yaml`` (a hinge set: ``origami_batch --hinge-set <out>/calibrated.yaml``,
``origami_sim --ros-args -p hinge_set:=<out>/calibrated.yaml``), per-trial hinge sets for a joint
fit, ``calibration.json``, PNG diagnostics and ``calibration.rrd``; prints the parameter table
(unidentifiable parameters named, without sigma) and the calibrated-vs-a-priori metrics.

The fit's independent simulations (the screened multi-start candidates, the forward-difference
Jacobian columns, the held-out bands, the emcee walkers) run in this process by default, or on a
Dask cluster (:mod:`origami_twin.execution`) with ``--workers N`` (an embedded local cluster of
N processes) or ``--scheduler ADDRESS``; the result is the same either way.
Exit status: 0 done, 1 refused input or no usable cluster (named on stderr), 2 bad arguments.
"""

from __future__ import annotations

import argparse
import contextlib
import logging
import math
import shlex
import sys
from collections.abc import Callable, Iterator, Sequence
from dataclasses import replace
from pathlib import Path
from typing import TypeVar

from tqdm import tqdm

from origami_twin.calibration.fit import FitSettings, MapFn, simulation_map
from origami_twin.calibration.outputs import format_metrics, format_parameters
from origami_twin.calibration.parameters import (
    CATALOGUE,
    ParameterError,
    parameter_set,
    read_parameter_file,
)
from origami_twin.calibration.run import calibrate, default_parameters
from origami_twin.calibration.trials import TrialRefusedError
from origami_twin.execution import ClusterSettings, ExecutionError


def _parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(prog="origami_calibrate", description=__doc__.split("\n")[0],
                                formatter_class=argparse.RawDescriptionHelpFormatter,
                                epilog="parameters: " + ", ".join(CATALOGUE))
    p.add_argument("bags", nargs="+", type=Path, help="trial bag directories")
    p.add_argument("--out", type=Path, default=Path("fits"), help="output folder (default fits)")
    p.add_argument("--parameters", type=Path,
                   help="YAML parameter file (what to estimate, bounds, priors, units)")
    p.add_argument("--estimate", nargs="+", metavar="NAME",
                   help="catalogue names to estimate (instead of a parameter file)")
    p.add_argument("--per-trial", nargs="*", default=None, metavar="NAME",
                   help="of those, the ones estimated once per trial")
    p.add_argument("--law", choices=("tape_spring", "monotone_spline"), default="tape_spring")
    p.add_argument("--window", type=float, help="fitted time after the release (s); default: "
                   "each trial's deployment time + margin")
    p.add_argument("--margin", type=float, default=0.25, help="see --window (s)")
    p.add_argument("--starts", type=int, default=2,
                   help="local least-squares runs (the later ones are skipped once one fits "
                        f"the data to their noise: reduced chi-square <= "
                        f"{FitSettings.good_fit_chi2:g})")
    p.add_argument("--screen", type=int, default=6, help="screened start candidates")
    p.add_argument("--max-nfev", type=int, default=30,
                   help="evaluations per local run (per horizon of it)")
    p.add_argument("--broyden-steps", type=int, default=FitSettings.broyden_steps,
                   help="most consecutive Jacobians by Broyden's update between forward "
                        "differences (0: a forward difference at every step; default "
                        "%(default)s)")
    p.add_argument("--horizons", nargs="*", type=float, default=list(FitSettings.horizons_s),
                   metavar="S",
                   help="each local run first fits the windows ending these times (s) after each "
                        "trial's measured deployment, in order, then the full window (none "
                        "given: the full window at once; default %(default)s)")
    p.add_argument("--loss", default="soft_l1", choices=("linear", "soft_l1", "huber", "cauchy"))
    p.add_argument("--validate", nargs="*", default=[], choices=("loo", "transfer"),
                   help="leave-one-trial-out and/or orientation transfer")
    p.add_argument("--mcmc", action="store_true", help="sample the posterior with emcee")
    p.add_argument("--mcmc-steps", type=int, default=40)
    p.add_argument("--no-plots", action="store_true", help="skip the PNGs and the Rerun file")
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--scheduler", help="run the simulations on an existing Dask scheduler, e.g. "
                   "tcp://host:8786 (default: in this process)")
    p.add_argument("--workers", type=int, default=None,
                   help="run the simulations on a local Dask cluster of this many processes")
    p.add_argument("-q", "--quiet", action="store_true")
    return p


T = TypeVar("T")
R = TypeVar("R")


@contextlib.contextmanager
def _counted(map_fn: MapFn, quiet: bool) -> Iterator[MapFn]:
    """``map_fn`` with a tqdm bar on stderr counting the simulations run (a fit's length is
    not known in advance: the bar shows the count and the rate; only on a terminal)."""
    with tqdm(desc="origami_calibrate", unit="sim", file=sys.stderr,
              disable=True if quiet else None) as bar:

        def counted(fn: Callable[[T], R], items: Sequence[T]) -> list[R]:
            results = map_fn(fn, items)
            bar.update(len(items))
            return results

        yield counted


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of ``origami_calibrate``."""
    args = _parser().parse_args(argv)
    logging.basicConfig(level=logging.WARNING, format="%(levelname)s %(name)s: %(message)s")

    def say(line: str) -> None:
        if not args.quiet:
            print(line, flush=True)

    try:
        if args.parameters:
            pset = read_parameter_file(args.parameters)
        elif args.estimate:
            pset = parameter_set(args.estimate, law=args.law, per_trial=args.per_trial or ())
        else:
            pset = default_parameters(len(args.bags))
            if args.law != pset.law:
                raise ParameterError("--law monotone_spline needs --estimate or --parameters "
                                     "naming the spline_moment_<k> knots")
    except ParameterError as err:
        print(f"origami_calibrate: {err}", file=sys.stderr)
        return 1
    settings = replace(FitSettings(), window_s=args.window, margin_s=args.margin,
                       starts=args.starts, screen=args.screen, max_nfev=args.max_nfev,
                       loss=args.loss, seed=args.seed, broyden_steps=args.broyden_steps,
                       horizons_s=tuple(args.horizons))
    if args.broyden_steps < 0:
        print(f"origami_calibrate: --broyden-steps must be 0 or more, got {args.broyden_steps}",
              file=sys.stderr)
        return 2
    if not all(math.isfinite(h) for h in args.horizons):
        print(f"origami_calibrate: --horizons must be finite times in seconds, got "
              f"{' '.join(map(str, args.horizons))}", file=sys.stderr)
        return 2
    if args.workers is not None and args.workers < 1:
        print(f"origami_calibrate: --workers must be at least 1, got {args.workers}",
              file=sys.stderr)
        return 2
    mcmc = {"steps": args.mcmc_steps, "burn": max(1, args.mcmc_steps // 4)} if args.mcmc else None
    try:
        cluster = (ClusterSettings(scheduler=args.scheduler, n_workers=args.workers,
                                   progress=False, log=say)
                   if args.scheduler or args.workers else None)
        with simulation_map(cluster) as map_fn, _counted(map_fn, args.quiet) as counted_map:
            cal = calibrate(args.bags, pset, settings, args.out, validate=args.validate,
                            mcmc=mcmc, map_fn=counted_map, progress=say, plots=not args.no_plots,
                            command=shlex.join(["origami_calibrate", *(argv or sys.argv[1:])]))
    except (TrialRefusedError, ParameterError, ValueError, ExecutionError) as err:
        print(f"origami_calibrate: {err}", file=sys.stderr)
        return 1
    print(format_parameters(cal.uncertainty))
    rows = [("a-priori", m) for m in cal.apriori] + [("calibrated", m) for m in cal.metrics]
    for key, held in cal.held_out.items():
        rows += [(key[:14], h.metrics) for h in held]
    print(format_metrics(rows))
    for key, held in cal.held_out.items():
        for h in held:
            lo, hi = h.deploy_band_s
            print(f"{key}: {h.metrics.trial}: deployment {h.metrics.deploy_measured_s:.4f} s "
                  f"measured, 95 % band [{lo:.4f}, {hi:.4f}] s"
                  f"{'' if h.inside_band else '  (OUTSIDE)'}")
    if cal.result.rejected:
        print(f"{len(cal.result.rejected)} candidate simulation(s) diverged and were penalised "
              f"(first: {cal.result.rejected[0].splitlines()[0][:200]})")
    for name, path in cal.files.items():
        say(f"wrote {name}: {path}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
