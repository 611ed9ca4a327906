"""Fuzzing of every reader through its tool's ``main`` (hypothesis, derandomized and bounded).

Each example is one seeded mutation (:func:`helpers.fuzz_targets.mutate`) of a seed file: the
shipped bag, third-party bags and mocap files (skipped with a message when absent), SYNTHETIC
C3D / Nexus CSV / TRC / hinge CSV files written by the helpers, the model file and a hinge
file. Pass: a refusal with a one-line reason, or exit 0 with a result the target's oracle
accepts; never a traceback, never an empty reason, never a silent wrong result. The longer
run with crash isolation is ``benchmarks/fuzz.py``.
"""

from __future__ import annotations

from random import Random

import pytest
from helpers.fuzz_targets import TARGETS, run_case
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

EXAMPLES = {
    "vicon_bag_check:shipped": 12,
    "vicon_bag_check:external": 12,
    "vicon_import:c3d": 12,
    "vicon_import:csv": 15,
    "vicon_import:trc": 15,
    "hinge_fit:csv": 10,
    "origami_batch:model": 8,
    "origami_batch:hinge_file": 8,
}
"""Examples per target: together about a minute on a quiet 2-core machine."""


@pytest.mark.parametrize("name", list(EXAMPLES))
def test_reader_refuses_with_a_reason_or_reads_right(name: str, tmp_path_factory) -> None:
    target = TARGETS[name]
    root = tmp_path_factory.mktemp(name.replace(":", "_"))
    seeds = target.seeds(root)
    if not seeds:
        pytest.skip(f"{name}: no seed files (third-party data absent: set ORIGAMI_EXTERNAL_DATA)")
    counter = iter(range(10**6))

    @settings(max_examples=EXAMPLES[name], derandomize=True, database=None, deadline=None,
              suppress_health_check=list(HealthCheck))
    @given(st.integers(min_value=0, max_value=2**32 - 1))
    def case(seed: int) -> None:
        rng = Random(seed)
        mutated = target.make_case(rng.choice(seeds), rng, root / f"case{next(counter)}")
        outcome, detail = run_case(target, mutated)
        assert outcome in ("ok", "refused"), f"{name}: {outcome}: {detail}"

    case()
