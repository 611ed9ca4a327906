"""One fitting run: data table -> Eq. 5 and Eq. 4 fits -> plots -> coefficient file."""

from dataclasses import dataclass, field
from pathlib import Path

from origami_sim.fitting import plots
from origami_sim.fitting.coefficient_file import write_coefficient_file
from origami_sim.fitting.eq4_fit import fit_eq4, select_terms
from origami_sim.fitting.eq5_fit import Eq5Fit, fit_eq5
from origami_sim.fitting.hinge_csv import HingeTable
from origami_sim.fitting.linear_fit import FitError, LinearFit
from origami_sim.hinges.primary_moment import COEFFICIENT_NAMES
from origami_sim.hinges.secondary_loads import STATE_NAMES

DEFAULT_SIGN_MAP = {"theta1": -1, "theta2": 1, "theta3": 1, "delta1": 1, "delta2": 1, "delta3": 1}
"""Table state = sign × hinge state. theta1 is mirrored as for the published tables: the data's
fold angle is positive when folded, the simulator's fold-4-3 theta1 negative (-180 deg)."""


@dataclass
class FitOptions:
    """Choices of one fitting run (angles/moments in the data's units)."""

    name: str = "fitted-hinge"
    eps: float = 1e-3
    """Eq. 5 numerical buffer, in the data's angle unit."""
    eq5_drop: tuple[str, ...] = ()
    eq4_states: tuple[str, ...] | None = None
    """States whose terms Eq. 4 keeps; default the state columns present in the data."""
    eq4_drop: tuple[str, ...] = ()
    loss: str = "linear"
    f_scale: float = 1.0
    use_weights: bool = True
    sign_map: dict[str, int] = field(default_factory=lambda: dict(DEFAULT_SIGN_MAP))
    load_sign: int = 1
    plots: bool = True


@dataclass
class FitReport:
    """What a run produced."""

    eq5: Eq5Fit | None
    eq4: dict[str, LinearFit]
    coefficient_file: Path
    plots: list[Path]

    def rows(self) -> list[tuple[str, str, int, int, float, float]]:
        """(load, law/branch, points, coefficients, R², RMSE) per fitted load."""
        out = []
        if self.eq5 is not None:
            for branch, f in (("Eq. 5 equal", self.eq5.equal), ("Eq. 5 opposite",
                                                                  self.eq5.opposite)):
                if f is not None:
                    out.append(("M01", branch, f.residuals.size, len(f.terms), f.r2, f.rmse))
        for ld, f in self.eq4.items():
            out.append((ld, "Eq. 4", f.residuals.size, len(f.terms), f.r2, f.rmse))
        return out


def run_fit(table: HingeTable, out_dir: Path, options: FitOptions) -> FitReport:
    """Fit M01 with Eq. 5 and every other load column with Eq. 4; write file and plots."""
    if set(options.sign_map) != set(STATE_NAMES) or any(
        v not in (1, -1) for v in options.sign_map.values()
    ):
        raise FitError(f"sign map needs +1/-1 for each of {STATE_NAMES}, got {options.sign_map}")
    if options.load_sign not in (1, -1):
        raise FitError("load sign must be +1 or -1")
    weights = table.weights if options.use_weights else None
    out_dir.mkdir(parents=True, exist_ok=True)
    eq5 = None
    if "M01" in table.loads:
        if "theta1" not in table.present_states:
            raise FitError(f"{table.source}: M01 needs a theta1 column for Eq. 5")
        terms = tuple(t for t in COEFFICIENT_NAMES if t not in options.eq5_drop)
        eq5 = fit_eq5(table.states[:, 0], table.loads["M01"], eps=options.eps, terms=terms,
                      weights=weights, loss=options.loss, f_scale=options.f_scale)
    secondary = {k: v for k, v in table.loads.items() if k != "M01"}
    eq4: dict[str, LinearFit] = {}
    if secondary:
        states = options.eq4_states if options.eq4_states is not None else table.present_states
        missing = set(states) - set(table.present_states)
        if missing:
            raise FitError(f"{table.source}: Eq. 4 states {sorted(missing)} have no data column")
        terms = select_terms(states, options.eq4_drop)
        eq4 = fit_eq4(table.states, secondary, terms, weights=weights, loss=options.loss,
                      f_scale=options.f_scale)
    path = write_coefficient_file(
        out_dir / f"{options.name}.yaml", name=options.name, source=table.source,
        units=table.units, sign_map=options.sign_map, load_sign=options.load_sign, eq5=eq5,
        eq4=eq4, options={"eps": options.eps, "loss": options.loss, "f_scale": options.f_scale,
                          "weighted": weights is not None, "eq5_dropped": list(options.eq5_drop),
                          "eq4_terms": list(next(iter(eq4.values())).terms) if eq4 else []},
        data_comments=table.comments,
    )
    written: list[Path] = []
    if options.plots:
        written = _plots(out_dir, options.name, table, eq5, eq4)
    return FitReport(eq5, eq4, path, written)


def _plots(out_dir: Path, name: str, table: HingeTable, eq5: Eq5Fit | None,
           eq4: dict[str, LinearFit]) -> list[Path]:
    paths = []
    units = table.units
    fits: list[tuple[str, LinearFit, str]] = []
    if eq5 is not None:
        paths.append(plots.eq5_fit_over_data(out_dir / f"{name}_M01_fit.png", eq5,
                                             units["angle"], units["moment"],
                                             f"{name}: M01, Eq. 5"))
        for branch, f in (("equal", eq5.equal), ("opposite", eq5.opposite)):
            if f is not None:
                fits.append((f"M01_{branch}", f, units["moment"]))
    for ld, f in eq4.items():
        unit = units["moment" if ld.startswith("M") else "force"]
        fits.append((ld, f, unit))
        paths.append(plots.eq4_fit_over_data(out_dir / f"{name}_{ld}_fit.png", f,
                                             table.loads[ld], unit, f"{name}: {ld}, Eq. 4"))
    for label, f, unit in fits:
        paths.append(plots.residual_histogram(out_dir / f"{name}_{label}_residuals.png",
                                              f.residuals, unit, f"{name}: {label} residuals"))
        paths.append(plots.normal_probability(out_dir / f"{name}_{label}_normal_probability.png",
                                              f.residuals, unit,
                                              f"{name}: {label} normal probability"))
    return paths
