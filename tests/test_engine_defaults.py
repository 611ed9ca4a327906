"""Robust defaults: every shipped preset and hinge set runs through the deployment and past it
with the simulator's default options (RK4 and adaptive), the projection converging or the step
retried smaller; a hinge set asked for on a variant it is not meant for is a typed error."""

import numpy as np
import pytest
from origami_sim.hinges.energy_budget import energy_budget
from origami_sim.hinges.registry import hinge_sets, load_hinge_model
from origami_sim.model.assembly import preset_request
from origami_sim.model.prototype import load_model
from origami_sim.simulate import HingeSetMismatchError, SimOptions, Simulation

DURATION_S = 1.5
"""Long enough for every deploying set to reach flat and swing past it (s)."""

_DEG_READING = ("the deg reading diverges at t = 0 (non-finite state): its Eq. 5 inverse terms "
                "are evaluated far outside their fit range; open defect (issue 12, robust defaults)")
_STIFF_RK4 = ("RK4 at the default 1e-4 s breaks the 1 % work-energy guard on this published law "
              "(stiff, releases several J); open defect (issue 12, robust defaults)")
KNOWN_FAILURES = {
    ("idealised", "tape-only", "adaptive"): "the closure projection does not converge at the "
    "flat-folded crossing (t = 0.848 s, every fold ~0: the vertex's bifurcation, G M^-1 G^T "
    "singular); open defect (issue 12, robust defaults)",
    ("idealised", "published-A1-rad", "rk4"): _STIFF_RK4,
    ("cup_up", "published-A3-scaled-rad", "rk4"): _STIFF_RK4,
    ("cup_down", "published-A3-scaled-rad", "rk4"): _STIFF_RK4,
    **{(preset, name, integ): _DEG_READING
       for preset, name in (("idealised", "published-A1-deg"), ("cup_up", "published-A3-printed-deg"),
                            ("cup_up", "published-A3-scaled-deg"),
                            ("cup_down", "published-A3-printed-deg"),
                            ("cup_down", "published-A3-scaled-deg"))
       for integ in ("rk4", "adaptive")},
}
"""Combinations that fail today (measured), each with its cause: strict xfails, so a fix shows."""


def _cases() -> list[object]:
    model = load_model()
    cases: list[object] = []
    for preset in model.presets:
        variant = preset_request(model, preset)[0]
        for name, info in hinge_sets().items():
            if info.variant in ("any", variant):
                for integrator in ("rk4", "adaptive"):
                    reason = KNOWN_FAILURES.get((preset, name, integrator))
                    marks = [pytest.mark.xfail(strict=True, reason=reason)] if reason else []
                    cases.append(pytest.param(preset, name, integrator, marks=marks))
    return cases


@pytest.mark.parametrize(("preset", "hinge_set", "integrator"), _cases())
def test_every_preset_and_hinge_set_runs_through_the_deployment(
    preset: str, hinge_set: str, integrator: str
) -> None:
    opts = SimOptions(duration=DURATION_S, integrator=integrator)
    traj = Simulation.from_preset(preset, hinge_set, options=opts).run()  # DivergenceError fails
    assert traj.t[-1] == pytest.approx(DURATION_S), "the run stopped before its duration"
    theta = np.degrees(np.abs(traj.hinge_states()["fold_4_3/theta1"]))
    budget = energy_budget(load_hinge_model(hinge_set))
    print(f"\n{preset} / {hinge_set} / {integrator}: min |theta1| {theta.min():.2f} deg, "
          f"rest {budget.rest_deg:.1f} deg, deployment {traj.deployment_time} s")
    if budget.rest_deg < 90.0:  # a set that deploys: the fold reaches its rest (or flat) and past
        assert theta.min() <= budget.rest_deg + 5.0
        assert np.max(traj.samples.closure_gap) <= 1e-9


def test_hinge_set_meant_for_another_variant_is_a_typed_error() -> None:
    with pytest.raises(HingeSetMismatchError, match="meant for the 1dof model, not 4dof"):
        Simulation.from_preset("cup_down", "published-A1-rad", "4dof")
    sim = Simulation.from_preset("cup_down", "published-A1-rad", "4dof",
                                 SimOptions(allow_hinge_set_mismatch=True, duration=0.0))
    assert sim.variant == "4dof"
