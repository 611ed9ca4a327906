"""Robust defaults: every shipped preset and hinge set runs through the deployment and past it
with the simulator's default options (RK4 and adaptive). The projection converges or the step
is retried smaller; a broken work-energy balance is integrated again finer, with a note; the
adaptive integrator crosses the flat state of tape-only, where the loop loses rank, through
the projection's stalled acceptance (``STALLED_TOL_FACTOR``). The deg readings, past any step,
are refused before the first one with their energy figures; a hinge set asked for on a variant
it is not meant for is a typed error."""

import numpy as np
import pytest
from origami_sim import simulate
from origami_sim.hinges.energy_budget import energy_budget
from origami_sim.hinges.registry import hinge_sets, load_hinge_model
from origami_sim.model.assembly import preset_request
from origami_sim.model.prototype import load_model
from origami_sim.simulate import (
    INTEGRABLE_RATIO,
    DivergenceError,
    HingeSetMismatchError,
    ImplausibleHingeLawError,
    SimOptions,
    Simulation,
)

DURATION_S = 1.5
"""Long enough for every deploying set to reach flat and swing past it (s)."""

NOT_INTEGRABLE = ("published-A1-deg", "published-A3-printed-deg", "published-A3-scaled-deg")
"""The deg readings: refused before the first step (see test_deg_readings_are_refused...)."""


def _cases() -> list[tuple[str, str, str]]:
    model = load_model()
    cases: list[tuple[str, str, str]] = []
    for preset in model.presets:
        variant = preset_request(model, preset)[0]
        for name, info in hinge_sets().items():
            if info.variant in ("any", variant) and name not in NOT_INTEGRABLE:
                cases += [(preset, name, integrator) for integrator in ("rk4", "adaptive")]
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


def test_a_stiff_law_breaking_the_energy_balance_is_integrated_again_finer(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    """Table A1 (rad) at RK4 1e-4 s: its barrier near 0.2 deg (~1e6 N·m/rad) breaks the 1 %
    work-energy guard; the run goes on from the last good sample at half the step, says so,
    and then holds the balance it is judged by."""
    opts = SimOptions(duration=DURATION_S, integrator="rk4")
    sim = Simulation.from_preset("idealised", "published-A1-rad", options=opts)
    traj = sim.run()
    (note,) = [n for n in traj.notes if "integrated again" in n]
    assert "work-energy balance broke" in note and "RK4 step 5e-05 s" in note
    s = traj.samples
    balance = s.kinetic + s.field_potential - s.hinge_work
    scale = np.maximum.accumulate(s.kinetic + np.abs(s.hinge_work - s.hinge_work[0]))
    assert np.all(np.abs(balance - balance[0]) <= opts.energy_guard * np.maximum(scale, 1e-12))
    # the same deployment as a run at the refined step from the start
    fine = Simulation.from_preset("idealised", "published-A1-rad",
                                  options=SimOptions(duration=DURATION_S, step=5e-5)).run()
    assert traj.deployment_time == pytest.approx(fine.deployment_time, abs=1e-3)
    # the refinement is what carries it: with none allowed the same run is a DivergenceError
    monkeypatch.setattr(simulate, "MAX_REFINEMENTS", 0)
    strict = Simulation.from_preset("idealised", "published-A1-rad", options=opts)
    with pytest.raises(DivergenceError, match="work-energy balance broke"):
        strict.run()


@pytest.mark.parametrize("hinge_set", NOT_INTEGRABLE)
def test_deg_readings_are_refused_before_the_first_step_with_their_figures(hinge_set: str) -> None:
    preset = "idealised" if "A1" in hinge_set else "cup_down"
    with pytest.raises(ImplausibleHingeLawError, match=r"releases .* J from .* x the tapes' "
                       r"capacity.*allow_implausible_law") as err:
        Simulation.from_preset(preset, hinge_set)
    ratio = float(str(err.value).split("(")[1].split(" x")[0])
    assert ratio > INTEGRABLE_RATIO
    budget = energy_budget(load_hinge_model(hinge_set))
    assert budget.ratio > 1e9  # the figures are the energy budget's, not a stand-in
    # told to try, it diverges at once, as a named error (never NaN)
    opts = SimOptions(duration=0.05, allow_implausible_law=True)
    with pytest.raises(DivergenceError, match="diverged at t = 0"):
        Simulation.from_preset(preset, hinge_set, options=opts).run()
