"""Robust defaults: a hinge set asked for on a variant it is not meant for is a typed error."""

import pytest
from origami_sim.simulate import HingeSetMismatchError, SimOptions, Simulation


def test_hinge_set_meant_for_another_variant_is_a_typed_error() -> None:
    with pytest.raises(HingeSetMismatchError, match="meant for the 1dof model, not 4dof"):
        Simulation.from_preset("cup_down", "published-A1-rad", "4dof")
    sim = Simulation.from_preset("cup_down", "published-A1-rad", "4dof",
                                 SimOptions(allow_hinge_set_mismatch=True, duration=0.0))
    assert sim.variant == "4dof"
