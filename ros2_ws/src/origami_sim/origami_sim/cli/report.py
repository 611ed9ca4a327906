"""``origami_report``: the paper-reproduction report (no ROS needed).

For every published coefficient set of the hinge registry (each documented reading is a set
of its own: ``python -m origami_sim.hinges``) and for the physics-based law (the registry
default), predict the first deployment of the models the set is meant for from the published
initial states (1-DOF: idealised; 4-DOF: cup-up and cup-down), and print one table row per run:
first-deployment time (s) or "did not deploy within T s", the hinge law's energy-budget verdict
from that start (:mod:`origami_sim.hinges.energy_budget`), and the peak closure error until
deployment (or T). A run that diverges says where; a law past the simulator's integrable
bound (:data:`origami_sim.simulate.INTEGRABLE_RATIO`) is "not integrated", with its figures.

Examples::

    origami_report                                   # everything, 2 s horizon
    origami_report --sets physical published-A1-rad --initial idealised --duration 0.5
    origami_report --json report.json --jobs 2

"First deployment" is the first time fold 4-3's |theta1| falls to ``--threshold-deg``. A
progress bar counting the runs goes to stderr when it is a terminal (``--no-progress``: none).
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from collections.abc import Sequence
from concurrent.futures import ProcessPoolExecutor, as_completed
from dataclasses import asdict, dataclass, replace
from pathlib import Path

import numpy as np
from origami_msgs_py.output_files import OutputError, check_writable, write_text
from origami_msgs_py.provenance import SYNTHETIC, Provenance
from tqdm import tqdm

from origami_sim.hinges.energy_budget import energy_budget
from origami_sim.hinges.registry import (
    HingeSetInfo,
    default_hinge_set,
    hinge_sets,
    load_hinge_model,
)
from origami_sim.simulate import DivergenceError, ImplausibleHingeLawError, SimOptions, Simulation

RUNS: dict[str, tuple[str, ...]] = {"1dof": ("idealised",), "4dof": ("cup_up", "cup_down")}
"""Published initial states of each model variant (MODEL.md section 3)."""


@dataclass
class Row:
    """One run of the report (SI units, names carry the unit)."""

    hinge_set: str
    reading: str
    variant: str
    initial_state: str
    start_fold_deg: float
    """|theta1| of fold 4-3 at the assembled start (deg)."""
    deployment_time_s: float | None
    outcome: str
    """``deployed``, ``not deployed``, ``diverged`` or ``not integrated`` (refused: the law
    is past the simulator's integrable bound)."""
    detail: str
    simulated_s: float
    energy_released_j: float
    energy_capacity_j: tuple[float, float]
    energy_verdict: str
    max_closure_gap_m: float | None
    max_closure_rotation_rad: float | None
    wall_s: float


def reading_of(info: HingeSetInfo) -> str:
    """The readings a set names, e.g. ``table_a3: printed-rad + table_a2: rad``."""
    parts = []
    for law in info.laws:
        stem = Path(str(law["file"])).stem
        parts.append(f"{stem}: {law['reading']}" if "reading" in law else stem)
    return " + ".join(parts)


def selected_sets(names: Sequence[str] | None) -> list[str]:
    """The published sets and the default (physics-based) set, or ``names`` (checked)."""
    sets = hinge_sets()
    if names:
        unknown = [n for n in names if n not in sets]
        if unknown:
            raise SystemExit(f"origami_report: unknown hinge sets {unknown}; have {list(sets)}")
        return list(names)
    default = default_hinge_set()
    return [default, *(n for n, info in sets.items() if info.published and n != default)]


def plan(sets: Sequence[str], initial: Sequence[str] | None) -> list[tuple[str, str, str]]:
    """``(hinge set, variant, initial state)`` of every run: each set on the variants it is for."""
    runs = []
    for name in sets:
        variant = hinge_sets()[name].variant
        for v in ("1dof", "4dof") if variant == "any" else (variant,):
            for state in RUNS[v]:
                if initial is None or state in initial:
                    runs.append((name, v, state))
    return runs


def run_one(name: str, variant: str, state: str, options: SimOptions) -> Row:
    """Simulate one row (to the first deployment or the horizon) and check the energy budget."""
    t_wall = time.perf_counter()
    info = hinge_sets()[name]
    refused = ""
    try:
        sim = Simulation.from_preset(state, name, variant, options)
    except ImplausibleHingeLawError as exc:  # the row says so; the start is still reported
        refused = str(exc)
        sim = Simulation.from_preset(state, name, variant,
                                     replace(options, allow_implausible_law=True))
    i = sim.event_index
    start_deg = float(np.degrees(abs(sim.y[i])))
    budget = energy_budget(load_hinge_model(name), start_deg=start_deg)
    detail = refused
    n = 0 if refused else round(options.duration * options.output_rate)
    try:
        # sample by sample, so that a failure inside the engine is located in time
        for k in range(1, n + 1):
            if sim.stopped:
                break
            sim.advance_to(k / options.output_rate)
    except DivergenceError as exc:
        detail = str(exc).split("; last good state")[0]
    except np.linalg.LinAlgError as exc:
        detail = (f"non-finite dynamics between t = {sim.t:.2f} and "
                  f"{sim.t + 1 / options.output_rate:.2f} s ({exc})")
    traj = sim.trajectory()
    deploy = sim.deployment_time
    if deploy is not None:
        outcome = "deployed"
    elif refused:
        outcome = "not integrated"
    elif detail:
        outcome = "diverged"
    else:
        outcome = "not deployed"
        detail = f"did not deploy within {options.duration:g} s"
    closure = traj.closure_summary() if len(traj) else {}
    return Row(
        hinge_set=name,
        reading=reading_of(info),
        variant=variant,
        initial_state=state.replace("_", "-"),
        start_fold_deg=start_deg,
        deployment_time_s=deploy,
        outcome=outcome,
        detail=detail,
        simulated_s=float(traj.t[-1]) if len(traj) else 0.0,
        energy_released_j=budget.released_j,
        energy_capacity_j=(budget.capacity_equal_j, budget.capacity_opposite_j),
        energy_verdict=budget.verdict,
        max_closure_gap_m=closure.get("max_gap_m"),
        max_closure_rotation_rad=closure.get("max_rotation_rad"),
        wall_s=time.perf_counter() - t_wall,
    )


def table(rows: Sequence[Row]) -> str:
    """The report as a fixed-width text table, then one line per footnote."""
    head = ("hinge set", "reading", "model", "initial", "first deployment",
            "energy released (J)", "budget", "max gap (m)", "max rot (rad)")
    lines = []
    notes: list[str] = []
    for r in rows:
        if r.outcome == "deployed":
            deployed = f"{r.deployment_time_s:.4f} s"
        elif r.outcome in ("diverged", "not integrated"):
            notes.append(f"[{len(notes) + 1}] {r.hinge_set} {r.variant} {r.initial_state}: {r.detail}")
            deployed = f"{r.outcome} [{len(notes)}]"
        else:
            deployed = r.detail
        verdict = "plausible" if r.energy_verdict == "plausible" else "IMPLAUSIBLE"
        if verdict != "plausible":
            notes.append(f"[{len(notes) + 1}] {r.hinge_set} from {r.start_fold_deg:.2f} deg: "
                         f"{r.energy_verdict}")
            verdict += f" [{len(notes)}]"
        gap = "-" if r.max_closure_gap_m is None else f"{r.max_closure_gap_m:.2e}"
        rot = "-" if r.max_closure_rotation_rad is None else f"{r.max_closure_rotation_rad:.2e}"
        lines.append((r.hinge_set, r.reading, r.variant, r.initial_state, deployed,
                      f"{r.energy_released_j:.4g}", verdict, gap, rot))
    widths = [max(len(str(x)) for x in col) for col in zip(head, *lines, strict=True)]

    def fmt(cells: Sequence[str]) -> str:
        return "  ".join(str(c).ljust(w) for c, w in zip(cells, widths, strict=True)).rstrip()

    out = [fmt(head), fmt(["-" * w for w in widths]), *(fmt(line) for line in lines)]
    if rows:
        low = min(r.energy_capacity_j[0] for r in rows)
        high = max(r.energy_capacity_j[1] for r in rows)
        out.append(f"strain-energy capacity of the two tapes over these start folds: "
                   f"{low:.3f} J (equal sense) to {high:.3f} J (opposite sense)")
    return "\n".join([*out, *notes])


def build_parser() -> argparse.ArgumentParser:
    """Command-line options."""
    p = argparse.ArgumentParser(
        prog="origami_report", description=__doc__,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    p.add_argument("--sets", nargs="+", metavar="SET",
                   help="hinge sets to report (default: the published sets and the default law)")
    p.add_argument("--initial", nargs="+", choices=["idealised", "cup-up", "cup-down"],
                   help="initial states to run (default: all published ones)")
    p.add_argument("--duration", type=float, default=2.0,
                   help="horizon T (s): 'did not deploy within T s' after it")
    p.add_argument("--integrator", choices=["rk4", "adaptive"], default="adaptive",
                   help="rk4 (the paper's, with --step) or adaptive (with --rtol); default adaptive")
    p.add_argument("--step", type=float, default=1e-4, help="RK4 step / adaptive first step (s)")
    p.add_argument("--rtol", type=float, default=1e-8, help="adaptive relative tolerance (-)")
    p.add_argument("--constraint", choices=["projection", "baumgarte"], default="projection",
                   help="loop closure: drift-free projection or Baumgarte (the paper's)")
    p.add_argument("--baumgarte-alpha", type=float, default=20.0, help="Baumgarte alpha (1/s)")
    p.add_argument("--baumgarte-beta", type=float, default=20.0, help="Baumgarte beta (1/s)")
    p.add_argument("--threshold-deg", type=float, default=1.0,
                   help="deployed when fold 4-3 |theta1| <= this (deg)")
    p.add_argument("--json", metavar="PATH", help="also write the rows as JSON ('-' = stdout only)")
    p.add_argument("--jobs", type=int, default=1, help="runs in parallel (processes)")
    p.add_argument("--force", action="store_true", help="replace an existing --json file")
    p.add_argument("--no-progress", action="store_true",
                   help="no progress bar (default: on a terminal)")
    return p


def main(argv: Sequence[str] | None = None) -> int:
    """Print the table (and write JSON); exit 0, or 2 on bad options."""
    args = build_parser().parse_args(argv)
    options = SimOptions(
        constraint=args.constraint, baumgarte_alpha=args.baumgarte_alpha,
        baumgarte_beta=args.baumgarte_beta, integrator=args.integrator, step=args.step,
        rtol=args.rtol, duration=args.duration, stop_at_deployment=True,
        deploy_threshold=float(np.radians(args.threshold_deg)),
    )
    try:
        options.validate()
        if args.json and args.json != "-":
            check_writable([Path(args.json)], args.force)  # before the runs
    except (ValueError, OutputError) as exc:
        print(f"origami_report: error: {exc}", file=sys.stderr)
        return 2
    initial = [s.replace("-", "_") for s in args.initial] if args.initial else None
    runs = plan(selected_sets(args.sets), initial)
    if not runs:
        print("origami_report: no run matches the selected sets and initial states",
              file=sys.stderr)
        return 2
    with tqdm(total=len(runs), desc="origami_report", unit="run", file=sys.stderr,
              disable=True if args.no_progress else None) as bar:  # None: only on a terminal
        if args.jobs > 1:
            with ProcessPoolExecutor(max_workers=args.jobs) as pool:
                futures = [pool.submit(run_one, *run, options) for run in runs]
                for _ in as_completed(futures):
                    bar.update()
                rows = [f.result() for f in futures]
        else:
            rows = []
            for run in runs:
                bar.set_postfix_str(" ".join(run), refresh=False)
                rows.append(run_one(*run, options))
                bar.update()
    header = (f"first deployment (|theta1| <= {args.threshold_deg:g} deg) within {args.duration:g} s; "
              f"{args.integrator}" + (f" rtol {args.rtol:g}" if args.integrator == "adaptive"
                                      else f" step {args.step:g} s")
              + f", {args.constraint}; initial states assembled on the closure constraint")
    provenance = Provenance.of_process(
        source="published initial states: " + ", ".join(sorted({s for _, _, s in runs})),
        data=SYNTHETIC,  # simulated, from the model's presets
        hinge_set=", ".join(dict.fromkeys(name for name, _, _ in runs)),
    )
    document = {"options": asdict(options), "rows": [asdict(r) for r in rows],
                "provenance": provenance.as_dict()}
    if args.json == "-":
        json.dump(document, sys.stdout, indent=2)
        print()
        return 0
    print(header)
    print(table(rows))
    if args.json:
        try:
            write_text(args.json, json.dumps(document, indent=2) + "\n", overwrite=args.force)
        except OutputError as exc:
            print(f"origami_report: error: {exc}", file=sys.stderr)
            return 2
        print(f"rows written to {args.json}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
