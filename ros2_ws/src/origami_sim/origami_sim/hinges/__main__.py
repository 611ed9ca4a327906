"""``python -m origami_sim.hinges``: list the registered hinge sets with their energy budgets."""

import argparse
import sys

import numpy as np

from origami_sim.hinges.energy_budget import energy_budget
from origami_sim.hinges.registry import default_hinge_set, hinge_sets, load_hinge_model


def max_stiffness(name: str, lo_deg: float = 0.05, hi_deg: float = 179.0) -> float:
    """Largest |dM01/dtheta1| (N·m/rad) over fold angles lo..hi deg: what limits the step."""
    model = load_hinge_model(name)
    fold = np.radians(np.geomspace(lo_deg, hi_deg, 4000))
    q = np.zeros(6)
    m = np.empty_like(fold)
    for i, x in enumerate(fold):
        q[0] = -x
        m[i] = model.load(q)[0]
    return float(np.max(np.abs(np.diff(m) / np.diff(fold))))


def main(argv: list[str] | None = None) -> int:
    """Print one block per set: description, variant, energy budget from 179 deg, stiffness."""
    parser = argparse.ArgumentParser(prog="python -m origami_sim.hinges", description=__doc__)
    parser.add_argument("--start-deg", type=float, default=179.0, help="folded start (deg)")
    args = parser.parse_args(argv)
    default = default_hinge_set()
    for name, info in hinge_sets().items():
        budget = energy_budget(load_hinge_model(name), start_deg=args.start_deg)
        tag = " (default)" if name == default else ""
        print(f"{name}{tag} [{info.variant}{', published' if info.published else ''}]")
        print(f"  {info.description}")
        print(f"  energy: {budget.released_j:.4g} J released to rest at {budget.rest_deg:.3g} deg"
              f" vs capacity {budget.capacity_equal_j:.3f}-{budget.capacity_opposite_j:.3f} J"
              f" -> {budget.verdict}")
        print(f"  moment at start {budget.moment_at_start_nm:.4g} N·m (theory steady "
              f"{budget.steady_moment_nm:.4g} N·m); max |dM/dtheta| {max_stiffness(name):.3g} "
              "N·m/rad")
    return 0


if __name__ == "__main__":
    sys.exit(main())
