"""The hinge-law plugin interface and the sum-of-laws hinge model.

Conventions (shared with the multibody engine through :func:`origami_sim.hinges.kernel.hinge_load`):

- Hinge state ``q = [theta1, theta2, theta3, delta1, delta2, delta3]``: 1-2-3 Euler angles (rad)
  of the outbound frame A1 relative to the inbound frame A0, and the displacement (m) of A1's
  origin from its deployed position, expressed in A0. ``qd`` is its time derivative.
- Hinge load ``[M01, M02, M03, N01, N02, N03]`` (N·m, N): the generalized load on the OUTBOUND
  body conjugate to ``q`` (a positive component tends to increase that state; the power the
  hinge delivers to the outbound body is ``load · qd``). The inbound body gets the reaction.
- Each law maps the hinge state to its own table coordinates (sign map, unit conversion)
  internally, from its packed parameters, so everything crossing this interface is SI.

Every law's maths lives in ONE numba function ``evaluate(p, q, qd, out) -> energy`` that adds
the law's load to ``out`` and returns its potential (J) or NaN when it has none; the compiled
kernel and the Python methods below both call that function.
"""

from abc import ABC, abstractmethod
from collections.abc import Callable, Iterable, Mapping
from dataclasses import dataclass
from typing import ClassVar

import numpy as np

EvaluateFn = Callable[[np.ndarray, np.ndarray, np.ndarray, np.ndarray], float]


def _state(x: Iterable[float] | np.ndarray, label: str) -> np.ndarray:
    v = np.ascontiguousarray(x, dtype=np.float64)
    if v.shape != (6,):
        raise ValueError(f"hinge {label} must have 6 components, got shape {v.shape}")
    return v


class HingeLaw(ABC):
    """One hinge force law: hinge state and rates (SI) -> 6-vector load at A0 (SI)."""

    kind: ClassVar[int]
    """Kernel tag from :mod:`origami_sim.hinges.kinds`."""
    evaluate: ClassVar[EvaluateFn]
    """The law's njit maths: ``evaluate(params, q, qd, out) -> potential (J) or NaN``."""
    name: str

    @abstractmethod
    def params(self) -> np.ndarray:
        """The packed float64 parameter vector read by :attr:`evaluate`."""

    @property
    @abstractmethod
    def conservative(self) -> bool:
        """True when the law's elastic part derives from a potential (``potential`` is not None)."""

    def load(self, q: Iterable[float], qd: Iterable[float] = (0.0,) * 6) -> np.ndarray:
        """Load ``[M01 M02 M03 (N·m), N01 N02 N03 (N)]`` on the outbound body at state ``q``."""
        out = np.zeros(6)
        type(self).evaluate(self.params(), _state(q, "state"), _state(qd, "rate"), out)
        return out

    def potential(self, q: Iterable[float]) -> float | None:
        """Potential energy (J) at ``q``, or None when the law has no potential."""
        out = np.zeros(6)
        e = type(self).evaluate(self.params(), _state(q, "state"), np.zeros(6), out)
        return None if np.isnan(e) else float(e)

    def __add__(self, other: "HingeLaw | HingeModel") -> "HingeModel":
        return HingeModel([self]) + other

    def __repr__(self) -> str:
        return f"{type(self).__name__}(name={self.name!r})"


@dataclass(frozen=True)
class LabLoads:
    """The laboratory's loads a hinge-set file can carry (a calibrated twin's rig, SI).

    Attributes:
        gravity_m_per_s2: gravity magnitude along -z of the world frame (m/s²).
        offload_line_length_m: length of the counterweighted offload lines (m), or None.
    """

    gravity_m_per_s2: float
    offload_line_length_m: float | None = None


class HingeModel:
    """A hinge force model: the sum of zero or more :class:`HingeLaw` (both tapes as ONE hinge).

    A hinge-set file may also carry the laws of the OTHER folds (``other_folds``: fold name ->
    model, e.g. calibrated Kapton damping) and the lab's loads (``lab_loads``); the simulator
    applies them when its caller gives none of its own (see :mod:`origami_sim.simulate`).
    """

    def __init__(
        self,
        laws: Iterable[HingeLaw] = (),
        name: str = "hinge",
        other_folds: Mapping[str, "HingeModel"] | None = None,
        lab_loads: LabLoads | None = None,
    ) -> None:
        self.laws: list[HingeLaw] = list(laws)
        self.name = name
        self.other_folds: dict[str, HingeModel] = dict(other_folds or {})
        self.lab_loads = lab_loads

    def __add__(self, other: "HingeLaw | HingeModel") -> "HingeModel":
        extra = other.laws if isinstance(other, HingeModel) else [other]
        return HingeModel([*self.laws, *extra], name=self.name, other_folds=self.other_folds,
                          lab_loads=self.lab_loads)

    def pack(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """``(kinds int64[n], offsets int64[n + 1], params float64[m])`` for the compiled kernel."""
        kinds = np.array([law.kind for law in self.laws], dtype=np.int64)
        blocks = [np.asarray(law.params(), dtype=np.float64) for law in self.laws]
        offsets = np.zeros(len(blocks) + 1, dtype=np.int64)
        offsets[1:] = np.cumsum([b.size for b in blocks])
        params = np.concatenate(blocks) if blocks else np.zeros(0)
        return kinds, offsets, params

    def load(self, q: Iterable[float], qd: Iterable[float] = (0.0,) * 6) -> np.ndarray:
        """Summed load ``[M01 M02 M03 (N·m), N01 N02 N03 (N)]`` on the outbound body."""
        q, qd = _state(q, "state"), _state(qd, "rate")
        out = np.zeros(6)
        for law in self.laws:
            type(law).evaluate(law.params(), q, qd, out)
        return out

    def potential(self, q: Iterable[float]) -> float | None:
        """Summed potential (J) at ``q``, or None if any law in the sum has no potential."""
        total = 0.0
        for law in self.laws:
            e = law.potential(q)
            if e is None:
                return None
            total += e
        return total

    @property
    def conservative(self) -> bool:
        """True when every law in the sum has a potential."""
        return all(law.conservative for law in self.laws)

    def __repr__(self) -> str:
        return f"HingeModel(name={self.name!r}, laws={self.laws!r})"
