"""The throughput entry point: an ensemble run is the same computation as one Simulation per run."""

import numpy as np
import pytest
from origami_sim.ensemble import Ensemble
from origami_sim.hinges.base import HingeModel
from origami_sim.hinges.spring_damper import LinearSpringDamper
from origami_sim.simulate import SimOptions, Simulation

OPTS = SimOptions(duration=0.5, step=1e-3)


def _law(k: float) -> HingeModel:
    return HingeModel([LinearSpringDamper([k, 2.0, 2.0, 100.0, 100.0, 100.0])])


def test_ensemble_runs_equal_independent_simulations() -> None:
    stiffness = [0.3, 0.4, 0.5]
    ens = Ensemble.from_preset("cup_down", hinge_set=_law(0.5), options=OPTS)
    res = ens.run(hinge_models=[_law(k) for k in stiffness], keep_trajectories=True)
    assert list(res.reasons) == ["", "", ""], res.reasons
    for i, k in enumerate(stiffness):
        traj = Simulation.from_preset("cup_down", hinge_set=_law(k), options=OPTS).run()
        np.testing.assert_allclose(res.states[i], traj.states, rtol=0, atol=1e-12)
        if traj.deployment_time is None:
            assert np.isnan(res.metrics["deployment_time_s"][i])
        else:
            assert res.metrics["deployment_time_s"][i] == pytest.approx(traj.deployment_time,
                                                                        abs=1e-12)
        assert res.metrics["peak_kinetic_J"][i] == pytest.approx(np.max(traj.samples.kinetic))
        assert res.metrics["max_closure_gap_m"][i] == pytest.approx(
            np.max(traj.samples.closure_gap), abs=1e-15)
        theta = res.hinge_states(i)["fold_4_3/theta1"]
        np.testing.assert_allclose(theta, traj.hinge_states()["fold_4_3/theta1"], atol=1e-12)
        # the run's own law decides its loads and energies, not the template's (k = 0.5)
        run = res.trajectory(i).samples
        np.testing.assert_allclose(run.hinge_load, traj.samples.hinge_load, rtol=0, atol=1e-9)
        np.testing.assert_allclose(run.hinge_potential, traj.samples.hinge_potential, atol=1e-12)
    # a stiffer spring deploys sooner
    dep = res.metrics["deployment_time_s"]
    assert np.all(np.isfinite(dep)) and dep[0] > dep[1] > dep[2]


def test_a_diverging_run_is_reported_and_the_others_complete() -> None:
    ens = Ensemble.from_preset("cup_down", hinge_set=_law(0.5),
                               options=SimOptions(duration=0.3, step=1e-2))
    res = ens.run(hinge_models=[_law(0.5), _law(5e6)])
    assert res.reasons[0] == ""
    assert res.reasons[1] != "" and not res.ok[1]
    assert res.rows()[1]["reason"] == res.reasons[1]


def test_an_ensemble_varies_parameters_only() -> None:
    ens = Ensemble.from_preset("cup_down", hinge_set=_law(0.5), options=OPTS)
    other = HingeModel([LinearSpringDamper([0.5] * 6), LinearSpringDamper([0.1] * 6)])
    with pytest.raises(ValueError, match="other law kinds"):
        ens.run(hinge_models=[other])
