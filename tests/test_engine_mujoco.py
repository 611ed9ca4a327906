"""Independent-engine cross-check: the four-panel unit in MuJoCo (benchmarks/engine_mujoco.py).

Runs when ``mujoco`` (a benchmark/test-only extra) imports; skips with a message otherwise.
Same model, same RK4 step: the fold angles agree over the deployment within the tolerance the
module states (MuJoCo's loop closure is soft).
"""

import importlib.util
import sys
from pathlib import Path

import numpy as np
import pytest

pytest.importorskip("mujoco", reason="mujoco (benchmark/test-only extra) is not installed")

_PATH = Path(__file__).resolve().parents[1] / "benchmarks" / "engine_mujoco.py"


def _module():
    spec = importlib.util.spec_from_file_location("engine_mujoco", _PATH)
    assert spec is not None and spec.loader is not None
    mod = importlib.util.module_from_spec(spec)
    sys.modules["engine_mujoco"] = mod
    spec.loader.exec_module(mod)
    return mod


def test_mujoco_and_this_engine_agree_on_the_fold_angles() -> None:
    em = _module()
    res = em.cross_check(duration=0.8, repeats=1)
    print(f"\nMuJoCo cross-check: deployment {(res.n_deploy - 1) * 0.01:.2f} s, max fold-angle "
          f"difference {res.max_diff_rad:.2e} rad, MuJoCo loop gap {res.mujoco_closure_m:.2e} m")
    assert res.n_deploy < len(res.t), "the spring did not deploy the unit within the span"
    assert np.max(np.abs(res.engine[: res.n_deploy, 2])) > np.radians(140)  # it moved a lot
    assert res.max_diff_rad <= em.ANGLE_TOL_RAD
    assert res.mujoco_closure_m < 2e-3  # MuJoCo's soft loop stays nearly closed
