"""Write a fit as a hinge coefficient file that :func:`origami_sim.hinges.load_hinge_model`
loads as it is (a ``laws:`` sum of an Eq. 5 law and an Eq. 4 law, units and sign map included).
"""

import datetime as dt
from collections.abc import Mapping
from pathlib import Path
from typing import Any

import yaml

from origami_sim.fitting.eq5_fit import Eq5Fit
from origami_sim.fitting.linear_fit import LinearFit
from origami_sim.hinges.secondary_loads import STATE_NAMES

_SI_STATE_UNIT = {"angle": "rad", "length": "m"}


def _stats(fit: LinearFit, unit: str) -> dict[str, Any]:
    return {"n_points": int(fit.residuals.size), "r2": round(fit.r2, 10),
            "rmse": f"{fit.rmse:.6g} {unit}", "loss": fit.loss,
            "condition": float(f"{fit.condition:.4g}")}


def write_coefficient_file(
    path: Path,
    *,
    name: str,
    source: str,
    units: Mapping[str, str],
    sign_map: Mapping[str, int],
    load_sign: int,
    eq5: Eq5Fit | None,
    eq4: Mapping[str, LinearFit] | None,
    options: Mapping[str, Any],
    data_comments: list[str] | None = None,
) -> Path:
    """Write the fitted laws with their table units, sign map and fit statistics.

    States absent from the data are declared in SI (no term uses them).
    """
    state_units = {q: units.get(q, _SI_STATE_UNIT[q]) for q in ("angle", "length")}
    laws: list[dict[str, Any]] = []
    if eq5 is not None:
        fits = {"equal_sense": eq5.equal, "opposite_sense": eq5.opposite}
        laws.append({
            "law": "eq5_primary_moment",
            "units": {"moment": units["moment"], "angle": state_units["angle"]},
            "sign_map": {"theta1": int(sign_map["theta1"])},
            "load_sign": int(load_sign),
            "eps": float(eq5.eps),
            "coefficients": {k: float(v) for k, v in eq5.coefficients.items()},
            "fit": {b: _stats(f, units["moment"]) for b, f in fits.items() if f is not None},
            # outside the fitted angle range the law is an extrapolation
            "data_range_theta1": [float(eq5.x.min()), float(eq5.x.max())],
        })
    if eq4:
        eq4_units = dict(state_units)
        for q in ("moment", "force"):
            if q in units:
                eq4_units[q] = units[q]
        laws.append({
            "law": "eq4_secondary_loads",
            "units": eq4_units,
            "sign_map": {s: int(sign_map[s]) for s in STATE_NAMES},
            "load_sign": int(load_sign),
            "loads": {ld: f.coefficient_dict() for ld, f in eq4.items()},
            "fit": {ld: _stats(f, units["moment" if ld.startswith("M") else "force"])
                    for ld, f in eq4.items()},
        })
    doc = {
        "name": name,
        "source": source,
        "data_comments": list(data_comments or []),
        "created": dt.datetime.now(dt.UTC).strftime("%Y-%m-%dT%H:%M:%SZ"),
        "fit_options": dict(options),
        "laws": laws,
    }
    header = (
        f"# Hinge coefficients fitted by hinge_fit from {source}.\n"
        "# Table units, the sign map (table state = sign x hinge state) and the load sign\n"
        "# (table load = load_sign x load on the outbound body) are declared per law; the\n"
        "# simulator loads this file as it is: hinge_set:=<this path>.\n"
    )
    path.write_text(header + yaml.safe_dump(doc, sort_keys=False, width=100))
    return path
