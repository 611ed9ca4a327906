"""Segment-frame registration: the constant transform from each Vicon segment to its model panel.

A Vicon segment frame is the operator's (Tracker: origin at the markers' centroid, axes along
the world axes when the object was created), so the recorded pose of panel ``i`` is
``W_T_S_i(t)`` while the twin needs the model's panel body frame ``W_T_P_i(t) = W_T_S_i(t) X_i``
(:mod:`origami_sim.model.prototype`: origin at the vertex, z normal to the deployed sheet, x
along fold 1-4). The deployment itself identifies every ``X_i`` (MODEL.md section 5):

1. **Fold axes** (:func:`~vicon_replay.registration.axes.sara_direction`): the three Kapton
   folds 1-4 (P4-P1), 2-1 (P1-P2) and 3-2 (P2-P3) are revolutes, so each one's direction is
   fixed in both of its panels. The tape-spring fold 4-3 is not used (not a pure revolute).
2. **Vertex** (:func:`~vicon_replay.registration.axes.common_point`): the point of every panel
   that all three Kapton pairs keep together: the common point of the fold axes, ``X_i``'s
   origin.
3. **Which half of each fold line is the panel edge**: the side of the vertex on which the
   panel's reference point lies (default: the segment origin, which Tracker puts at the
   markers' centroid, on the panel; give another point of the panel in the segment frame when
   the origin was moved off it).
4. **P1 and P2** carry two Kapton folds each: their model axes are the rotation that best
   carries the model's fold rays (fold 1-4 at 0, fold 2-1 at +alpha, fold 3-2 at 180 deg in the
   sheet) onto the measured ones (Wahba's problem). The sector angle alpha is estimated from
   the angle between the rays (P1: alpha, P2: 180 deg - alpha) and compared with the model's.
5. **Layout**: in the model's layout fold 2-1 folds positive (prototype.yaml's axis signs). A
   prototype built in the mirror image folds it negative; its recording is then reflected
   (``world y -> -y`` and ``segment y -> -y``: :data:`MIRROR`) and registered again, so that the
   hinge states of a mirrored build follow the model's sign conventions (the twin's world is
   then the mirror image of the lab's).
6. **P3 and P4** carry one Kapton fold each (3-2, 1-4): their rotation about it is fixed at the
   deployed rest, where the rigid Miura motion gives folds 1-4 and 3-2 from the measured fold
   2-1 (``tan(rho / 2) = cos(alpha) tan(fold_2_1 / 2)``, exact for the model's kinematics; the
   correction is ~0.5 deg at a rest 1 deg short of flat), so the panels need not rest flat.

The result carries residuals (m, rad) and conditioning; a motion that does not determine the
transforms (a fold that barely turned, a trial that never deployed, axes that do not meet) is
refused with :class:`RegistrationError`, whose one-line message has the numbers.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import NDArray
from origami_sim.model.assembly import miura_rho
from origami_sim.model.prototype import PANELS, PrototypeModel
from scipy.spatial.transform import Rotation

from vicon_replay.registration.axes import (
    AxisFit,
    common_point,
    mean_rotation,
    relative_angle,
    sara_direction,
)

FloatArray = NDArray[np.float64]

MIRROR = np.diag([1.0, -1.0, 1.0])
"""The reflection applied to the world and to every segment frame of a mirrored build."""

KAPTON_FOLDS: dict[str, tuple[str, str]] = {
    "fold_1_4": ("P4", "P1"),
    "fold_2_1": ("P1", "P2"),
    "fold_3_2": ("P2", "P3"),
}
"""The revolute folds used for registration: fold -> (inbound, outbound) panel."""

MODEL_RAYS = {"fold_1_4": "0", "fold_2_1": "+alpha", "fold_3_2": "180", "fold_4_3": "-alpha"}
"""The fold layout (prototype.yaml's ``ray`` values) this registration is written for."""


class RegistrationError(ValueError):
    """The recording does not determine the segment transforms; the message says why."""


@dataclass(frozen=True)
class RegistrationLimits:
    """When a motion is refused (SI units).

    Attributes:
        min_frames: Fewest frames with all four panels.
        min_fold_turn_rad: Each Kapton fold must turn at least this much (its axis is otherwise
            not determined to a fraction of a degree).
        max_axis_residual_rad: RMS misfit of a fold's axis above which it is no revolute.
        max_vertex_residual_m: RMS gap of the fold axes' common point above which they do
            not meet (a wrong topic map, a panel frame swapped).
        deployed_within_rad: Frames with fold 2-1 within this of flat are the deployed rest.
        min_rest_frames: Fewest such frames.
        min_reference_m: A panel's reference point must lie this far along the fold rays from
            the vertex to tell on which side of the vertex the panel is.
        max_sector_disagreement_rad: P1's and P2's estimates of the sector angle must agree to
            this (a flat-foldable vertex: P1 spans alpha, P2 180 deg - alpha); a topic map that
            swaps panels breaks it.
    """

    min_frames: int = 20
    min_fold_turn_rad: float = np.radians(30.0)
    max_axis_residual_rad: float = np.radians(1.0)
    max_vertex_residual_m: float = 2.0e-3
    deployed_within_rad: float = np.radians(10.0)
    min_rest_frames: int = 5
    min_reference_m: float = 10.0e-3
    max_sector_disagreement_rad: float = np.radians(1.0)


@dataclass(frozen=True)
class SegmentTrack:
    """One segment's recorded poses in ``world``.

    Attributes:
        stamps_ns: (n,) header stamps (ns), increasing.
        rotations: (n, 3, 3) segment axes in world.
        translations: (n, 3) segment origin in world (m).
    """

    stamps_ns: NDArray[np.int64]
    rotations: FloatArray
    translations: FloatArray


@dataclass(frozen=True)
class SegmentTransform:
    """``X``: the model panel frame in its segment frame (``W_T_P = W_T_S X``).

    Attributes:
        rotation: (3, 3) model panel axes in segment coordinates.
        translation: (3,) model panel origin (the vertex) in segment coordinates (m).
    """

    rotation: FloatArray
    translation: FloatArray

    def to_dict(self) -> dict[str, list[float]]:
        """YAML-able: ``translation_m`` and ``quaternion_xyzw``."""
        quaternion = Rotation.from_matrix(self.rotation).as_quat(canonical=True)
        return {
            "translation_m": [round(float(v), 9) for v in self.translation],
            "quaternion_xyzw": [round(float(v), 12) for v in quaternion],
        }

    @classmethod
    def from_dict(cls, values: Mapping[str, Any], where: str) -> SegmentTransform:
        """Inverse of :meth:`to_dict`; ``where`` names the entry in error messages."""
        try:
            t = np.asarray(values["translation_m"], dtype=np.float64)
            q = np.asarray(values["quaternion_xyzw"], dtype=np.float64)
        except (KeyError, TypeError, ValueError) as exc:
            raise ValueError(
                f"{where}: expected translation_m [x, y, z] and quaternion_xyzw [x, y, z, w] ({exc})"
            ) from None
        if t.shape != (3,) or q.shape != (4,) or not np.all(np.isfinite(np.r_[t, q])):
            raise ValueError(f"{where}: expected 3 finite translation_m and 4 quaternion_xyzw")
        if abs(np.linalg.norm(q) - 1.0) > 1e-6:
            raise ValueError(f"{where}: quaternion_xyzw has norm {np.linalg.norm(q):.6f}, need 1")
        return cls(Rotation.from_quat(q).as_matrix(), t)


@dataclass(frozen=True)
class Registration:
    """The segment transforms of one rig and how well the motion determined them.

    Attributes:
        transforms: Panel -> :class:`SegmentTransform`.
        mirrored: The build is the mirror image of the model's layout (see :data:`MIRROR`).
        sector_angle_rad: Estimated sector angle alpha (rad).
        sector_angle_by_panel_rad: Its estimate from P1 (alpha) and from P2 (pi - its angle).
        model_sector_angle_rad: The model file's alpha (rad).
        axis_residual_rad: Per Kapton fold, SARA's RMS misfit (rad).
        axis_turned_rad: Per Kapton fold, the range it turned through in the recording (rad).
        axis_conditioning: Per Kapton fold, SARA's second smallest singular value (0: the
            axis is undetermined; ~ 2 sin(turn / 2) at best).
        vertex_rms_m, vertex_max_m: Gap between the fold axes' common point as seen from the
            two panels of each Kapton fold (m).
        vertex_condition: Condition number of the vertex least squares.
        rest_scatter_rad: RMS scatter of the P3/P4 rotations over the rest frames (rad).
        miura_residual_rad: RMS over all frames of the registered folds 1-4 and 3-2 minus the
            rigid Miura motion's values from fold 2-1 (rad): the model's kinematics check.
        frames: Frames with all four panels used.
        rest_frames: Of these, frames at the deployed rest.
    """

    transforms: dict[str, SegmentTransform]
    mirrored: bool
    sector_angle_rad: float
    sector_angle_by_panel_rad: dict[str, float]
    model_sector_angle_rad: float
    axis_residual_rad: dict[str, float]
    axis_turned_rad: dict[str, float]
    axis_conditioning: dict[str, float]
    vertex_rms_m: float
    vertex_max_m: float
    vertex_condition: float
    rest_scatter_rad: float
    miura_residual_rad: float
    frames: int
    rest_frames: int
    provenance: dict[str, str] = field(default_factory=dict)

    def model_pose(
        self, panel: str, rotation: FloatArray, translation: FloatArray
    ) -> tuple[FloatArray, FloatArray]:
        """The model panel frame's pose in world from its segment's pose (see :func:`apply`)."""
        return apply(self.transforms[panel], self.mirrored, rotation, translation)

    def to_dict(self) -> dict[str, Any]:
        """YAML-able, units in the keys (what a rig description stores)."""

        def deg(values: Mapping[str, float]) -> dict[str, float]:
            return {k: round(float(np.degrees(v)), 6) for k, v in values.items()}

        return {
            "layout": "mirror" if self.mirrored else "model",
            "segments": {p: t.to_dict() for p, t in self.transforms.items()},
            "sector_angle_deg": round(float(np.degrees(self.sector_angle_rad)), 6),
            "sector_angle_by_panel_deg": deg(self.sector_angle_by_panel_rad),
            "model_sector_angle_deg": round(float(np.degrees(self.model_sector_angle_rad)), 6),
            "residuals": {
                "axis_rms_deg": deg(self.axis_residual_rad),
                "vertex_rms_mm": round(self.vertex_rms_m * 1e3, 6),
                "vertex_max_mm": round(self.vertex_max_m * 1e3, 6),
                "rest_scatter_deg": round(float(np.degrees(self.rest_scatter_rad)), 6),
                "miura_rms_deg": round(float(np.degrees(self.miura_residual_rad)), 6),
            },
            "conditioning": {
                "fold_turned_deg": deg(self.axis_turned_rad),
                "axis_second_singular_value": {
                    k: round(float(v), 6) for k, v in self.axis_conditioning.items()
                },
                "vertex_condition_number": round(float(self.vertex_condition), 3),
                "frames": self.frames,
                "rest_frames": self.rest_frames,
            },
            "provenance": dict(self.provenance),
        }

    @classmethod
    def from_dict(cls, values: Mapping[str, Any], where: str = "registration") -> Registration:
        """Inverse of :meth:`to_dict` (a rig description's stored registration)."""
        try:
            layout = values["layout"]
            segments = values["segments"]
            res, cond = values["residuals"], values["conditioning"]
            if layout not in ("model", "mirror"):
                raise ValueError(f"layout must be 'model' or 'mirror', got {layout!r}")
            missing = [p for p in PANELS if p not in segments]
            if missing:
                raise ValueError(f"segments lack {missing}")

            def rad(d: Mapping[str, float]) -> dict[str, float]:
                return {k: float(np.radians(v)) for k, v in d.items()}

            return cls(
                transforms={
                    p: SegmentTransform.from_dict(segments[p], f"{where}.segments.{p}")
                    for p in PANELS
                },
                mirrored=layout == "mirror",
                sector_angle_rad=float(np.radians(values["sector_angle_deg"])),
                sector_angle_by_panel_rad=rad(values["sector_angle_by_panel_deg"]),
                model_sector_angle_rad=float(np.radians(values["model_sector_angle_deg"])),
                axis_residual_rad=rad(res["axis_rms_deg"]),
                axis_turned_rad=rad(cond["fold_turned_deg"]),
                axis_conditioning=dict(cond["axis_second_singular_value"]),
                vertex_rms_m=float(res["vertex_rms_mm"]) * 1e-3,
                vertex_max_m=float(res["vertex_max_mm"]) * 1e-3,
                vertex_condition=float(cond["vertex_condition_number"]),
                rest_scatter_rad=float(np.radians(res["rest_scatter_deg"])),
                miura_residual_rad=float(np.radians(res["miura_rms_deg"])),
                frames=int(cond["frames"]),
                rest_frames=int(cond["rest_frames"]),
                provenance={str(k): str(v) for k, v in (values.get("provenance") or {}).items()},
            )
        except (KeyError, TypeError, ValueError) as exc:
            detail = f"missing key {exc}" if isinstance(exc, KeyError) else str(exc)
            raise ValueError(f"{where}: not a stored registration ({detail})") from None

    def summary_lines(self) -> list[str]:
        """Human-readable residuals and conditioning, one quantity per line."""
        lines = [
            f"layout: {'MIRROR image of the model' if self.mirrored else 'the model'}",
            f"sector angle: {np.degrees(self.sector_angle_rad):.3f} deg measured "
            f"(P1 {np.degrees(self.sector_angle_by_panel_rad['P1']):.3f}, "
            f"P2 {np.degrees(self.sector_angle_by_panel_rad['P2']):.3f}), model file "
            f"{np.degrees(self.model_sector_angle_rad):.3f} deg",
            f"vertex: rms {self.vertex_rms_m * 1e3:.3f} mm, max {self.vertex_max_m * 1e3:.3f} mm, "
            f"condition {self.vertex_condition:.1f}",
        ]
        for fold in KAPTON_FOLDS:
            lines.append(
                f"{fold}: axis rms {np.degrees(self.axis_residual_rad[fold]):.4f} deg, turned "
                f"{np.degrees(self.axis_turned_rad[fold]):.1f} deg, conditioning "
                f"{self.axis_conditioning[fold]:.3f}"
            )
        lines.append(
            f"rest: {self.rest_frames} of {self.frames} frames, scatter "
            f"{np.degrees(self.rest_scatter_rad):.4f} deg; Miura kinematics rms "
            f"{np.degrees(self.miura_residual_rad):.4f} deg"
        )
        return lines


def apply(
    transform: SegmentTransform, mirrored: bool, rotation: FloatArray, translation: FloatArray
) -> tuple[FloatArray, FloatArray]:
    """Pose of the model panel frame in world, ``(R, p)``, from its segment's ``(R, p)``.

    ``W_T_P = W_T_S X``, after reflecting the segment pose with :data:`MIRROR` for a mirrored
    build. Works on one pose ((3, 3), (3,)) or on stacks ((n, 3, 3), (n, 3)).
    """
    R = np.asarray(rotation, dtype=np.float64)
    p = np.asarray(translation, dtype=np.float64)
    if mirrored:
        R = MIRROR @ R @ MIRROR
        p = p @ MIRROR
    return R @ transform.rotation, p + R @ transform.translation


def _fold_axis(model: PrototypeModel, fold: str, alpha: float) -> FloatArray:
    """``a01`` of a fold in the pattern frame for sector angle ``alpha`` (rad)."""
    angle = {"0": 0.0, "180": np.pi, "+alpha": alpha, "-alpha": -alpha}[MODEL_RAYS[fold]]
    ray = np.array([np.cos(angle), np.sin(angle), 0.0])
    return float(model.folds[fold]["axis_sign"]) * ray


def _ray_sign(axis: FloatArray, vertex: FloatArray, reference: FloatArray, what: str,
              limits: RegistrationLimits) -> float:
    along = float(axis @ (reference - vertex))
    if abs(along) < limits.min_reference_m:
        raise RegistrationError(
            f"{what}: the panel's reference point lies {along * 1e3:.1f} mm along the fold line "
            f"from the vertex (need >= {limits.min_reference_m * 1e3:.0f} mm to tell which half "
            "of the line is the panel edge); give reference_point_m, a point on the panel in "
            "the segment frame"
        )
    return 1.0 if along > 0.0 else -1.0


def _wahba(measured: list[FloatArray], pattern: list[FloatArray]) -> FloatArray:
    """The rotation R (segment <- pattern) minimising sum |R u_i - r_i|^2."""
    B = sum(np.outer(r, u) for r, u in zip(measured, pattern, strict=True))
    u, _, vt = np.linalg.svd(B)
    d = np.sign(np.linalg.det(u @ vt))
    return u @ np.diag([1.0, 1.0, d]) @ vt


def _miura_rho(fold_2_1: FloatArray, alpha: float) -> FloatArray:
    """Folds 1-4 = 3-2 of the rigid Miura motion from fold 2-1 (rad), with fold 2-1's sign."""
    return np.sign(fold_2_1) * miura_rho(fold_2_1, alpha)


def _folded_sense(model: PrototypeModel) -> float:
    """Sign of fold 2-1 when folded in the model's layout (from its initial-state presets)."""
    signs = {
        float(np.sign(preset["fold_2_1_deg"]))
        for preset in model.presets.values()
        if isinstance(preset, dict) and preset.get("fold_2_1_deg")
    }
    if len(signs) != 1:
        raise RegistrationError(
            f"model {model.source}: the initial_states presets must give fold_2_1_deg of one "
            f"sign (the folded sense of fold 2-1); found signs {sorted(signs)}"
        )
    return signs.pop()


def _axis_angle(axis: FloatArray, angle: FloatArray) -> FloatArray:
    return Rotation.from_rotvec(np.outer(np.atleast_1d(angle), axis)).as_matrix()


def register_segments(
    tracks: Mapping[str, SegmentTrack],
    model: PrototypeModel,
    *,
    reference_points: Mapping[str, FloatArray] | None = None,
    limits: RegistrationLimits | None = None,
) -> Registration:
    """Register the four segments of a deployment recording (see the module docstring).

    Args:
        tracks: Panel ("P1".."P4", the model's names) -> its segment's recorded poses.
        model: The model (fold axis signs; its sector angle is compared, not imposed).
        reference_points: Panel -> a point on the panel in its segment frame (m); default
            the segment origin.
        limits: Refusal thresholds.

    Raises:
        RegistrationError: The motion does not determine the transforms (reason with numbers).
    """
    limits = limits or RegistrationLimits()
    rays = {f: str(model.folds[f]["ray"]).replace(" ", "") for f in MODEL_RAYS}
    if rays != MODEL_RAYS:
        raise RegistrationError(
            f"model {model.source}: fold rays {rays}; registration expects {MODEL_RAYS}"
        )
    missing = [p for p in PANELS if p not in tracks]
    if missing:
        raise RegistrationError(
            f"no poses for panel(s) {missing}; registration needs all of {list(PANELS)}"
        )
    common = tracks[PANELS[0]].stamps_ns
    for p in PANELS[1:]:
        common = np.intersect1d(common, tracks[p].stamps_ns)
    if common.size < limits.min_frames:
        counts = {p: int(tracks[p].stamps_ns.size) for p in PANELS}
        raise RegistrationError(
            f"{common.size} frames hold all four panels (per panel {counts}); "
            f"need >= {limits.min_frames}"
        )
    R: dict[str, FloatArray] = {}
    t: dict[str, FloatArray] = {}
    for p in PANELS:
        index = np.searchsorted(tracks[p].stamps_ns, common)
        R[p] = np.asarray(tracks[p].rotations, dtype=np.float64)[index]
        t[p] = np.asarray(tracks[p].translations, dtype=np.float64)[index]
        if not (np.all(np.isfinite(R[p])) and np.all(np.isfinite(t[p]))):
            raise RegistrationError(f"panel {p}: non-finite poses among the common frames")
    refs = {p: np.zeros(3) for p in PANELS}
    for p, point in (reference_points or {}).items():
        refs[p] = np.asarray(point, dtype=np.float64)
    first = _solve(R, t, refs, model, limits, mirrored=False)
    if first is not None:
        return first
    R = {p: MIRROR @ r @ MIRROR for p, r in R.items()}
    t = {p: v @ MIRROR for p, v in t.items()}
    refs = {p: MIRROR @ v for p, v in refs.items()}
    second = _solve(R, t, refs, model, limits, mirrored=True)
    if second is None:  # pragma: no cover - a reflection always flips the fold sense
        raise RegistrationError("fold 2-1 folds the wrong way in both layouts")
    return second


def _solve(
    R: dict[str, FloatArray],
    t: dict[str, FloatArray],
    refs: dict[str, FloatArray],
    model: PrototypeModel,
    limits: RegistrationLimits,
    mirrored: bool,
) -> Registration | None:
    """One layout's registration; ``None`` when fold 2-1 folds against the model's sense."""
    fits: dict[str, AxisFit] = {}
    for fold, (a, b) in KAPTON_FOLDS.items():
        fit = sara_direction(R[a], R[b])
        name = f"{fold} ({a}-{b})"
        if fit.turned_rad < limits.min_fold_turn_rad:
            raise RegistrationError(
                f"{name} turned through only {np.degrees(fit.turned_rad):.1f} deg in "
                f"{len(R[a])} frames; its axis is determined only by a turn >= "
                f"{np.degrees(limits.min_fold_turn_rad):.0f} deg (did the trial deploy?)"
            )
        if fit.rms_residual_rad > limits.max_axis_residual_rad:
            raise RegistrationError(
                f"{name} is not a revolute between these segments: axis misfit rms "
                f"{np.degrees(fit.rms_residual_rad):.2f} deg > "
                f"{np.degrees(limits.max_axis_residual_rad):.2f} deg (topic map swapped?)"
            )
        fits[fold] = fit
    vertex = common_point(R, t, list(KAPTON_FOLDS.values()))
    if vertex.rms_residual_m > limits.max_vertex_residual_m:
        raise RegistrationError(
            f"the fold axes do not meet: common-point gap rms {vertex.rms_residual_m * 1e3:.2f} mm "
            f"> {limits.max_vertex_residual_m * 1e3:.1f} mm (condition {vertex.condition_number:.0f};"
            " topic map swapped, or not one vertex?)"
        )
    v = vertex.points
    # The fold rays (unit, from the vertex along the panel edge) in P1's and P2's segments.
    f14, f21, f32 = fits["fold_1_4"], fits["fold_2_1"], fits["fold_3_2"]
    r14 = f14.in_b * _ray_sign(f14.in_b, v["P1"], refs["P1"], "P1, fold 1-4", limits)
    s21_p1 = _ray_sign(f21.in_a, v["P1"], refs["P1"], "P1, fold 2-1", limits)
    s21_p2 = _ray_sign(f21.in_b, v["P2"], refs["P2"], "P2, fold 2-1", limits)
    if s21_p1 != s21_p2:
        raise RegistrationError(
            "P1 and P2 lie on opposite halves of fold 2-1's line; their reference points "
            "cannot both be on their panels"
        )
    r21_p1, r21_p2 = s21_p1 * f21.in_a, s21_p2 * f21.in_b
    r32 = f32.in_a * _ray_sign(f32.in_a, v["P2"], refs["P2"], "P2, fold 3-2", limits)
    alpha_p1 = float(np.arccos(np.clip(r14 @ r21_p1, -1.0, 1.0)))
    alpha_p2 = float(np.pi - np.arccos(np.clip(r21_p2 @ r32, -1.0, 1.0)))
    alpha = 0.5 * (alpha_p1 + alpha_p2)
    if abs(alpha_p1 - alpha_p2) > limits.max_sector_disagreement_rad or not 0.0 < alpha < np.pi / 2:
        raise RegistrationError(
            f"P1's fold rays span {np.degrees(alpha_p1):.1f} deg and P2's "
            f"{180.0 - np.degrees(alpha_p2):.1f} deg; the model's layout needs alpha and "
            f"180 - alpha with alpha < 90 deg (agreeing to "
            f"{np.degrees(limits.max_sector_disagreement_rad):.1f} deg): the topic map does not "
            "put the panels where the model has them (panels swapped?)"
        )
    u14 = np.array([1.0, 0.0, 0.0])
    u21 = np.array([np.cos(alpha), np.sin(alpha), 0.0])
    u32 = np.array([-1.0, 0.0, 0.0])
    X = {"P1": _wahba([r14, r21_p1], [u14, u21]), "P2": _wahba([r21_p2, r32], [u21, u32])}
    P1 = R["P1"] @ X["P1"]
    P2 = R["P2"] @ X["P2"]
    a21 = _fold_axis(model, "fold_2_1", alpha)
    fold_2_1 = relative_angle(P1, P2, a21)
    folded = int(np.argmax(np.abs(fold_2_1)))
    if abs(fold_2_1[folded]) < limits.min_fold_turn_rad:
        raise RegistrationError(
            f"fold 2-1 never folded beyond {np.degrees(abs(fold_2_1[folded])):.1f} deg; "
            "the layout (model or mirror) follows from the folded state"
        )
    model_sense = _folded_sense(model)
    if np.sign(fold_2_1[folded]) != model_sense:
        return None
    rest = np.abs(fold_2_1) <= limits.deployed_within_rad
    if np.count_nonzero(rest) < limits.min_rest_frames:
        raise RegistrationError(
            f"the trial never deployed: fold 2-1 came no closer than "
            f"{np.degrees(np.min(np.abs(fold_2_1))):.1f} deg to flat, in {np.count_nonzero(rest)} "
            f"frames within {np.degrees(limits.deployed_within_rad):.0f} deg (need "
            f">= {limits.min_rest_frames}); the deployed rest fixes P3's and P4's frames"
        )
    rho = _miura_rho(fold_2_1[rest], alpha)
    a14 = _fold_axis(model, "fold_1_4", alpha)
    a32 = _fold_axis(model, "fold_3_2", alpha)
    # W_R_P4 = W_R_P1 Rot(a14, rho)^T and W_R_P3 = W_R_P2 Rot(a32, rho) (inbound^T outbound).
    x4 = np.einsum("nji,njk->nik", R["P4"][rest], P1[rest] @ _axis_angle(a14, -rho))
    x3 = np.einsum("nji,njk->nik", R["P3"][rest], P2[rest] @ _axis_angle(a32, rho))
    X["P4"], X["P3"] = mean_rotation(x4), mean_rotation(x3)
    scatter = [
        Rotation.from_matrix(np.einsum("ij,njk->nik", X[p].T, x)).magnitude()
        for p, x in (("P4", x4), ("P3", x3))
    ]
    P3, P4 = R["P3"] @ X["P3"], R["P4"] @ X["P4"]
    expected = _miura_rho(fold_2_1, alpha)
    miura = np.concatenate(
        [relative_angle(P4, P1, a14) - expected, relative_angle(P2, P3, a32) - expected]
    )
    transforms = {p: SegmentTransform(X[p], v[p]) for p in PANELS}
    return Registration(
        transforms=transforms,
        mirrored=mirrored,
        sector_angle_rad=alpha,
        sector_angle_by_panel_rad={"P1": alpha_p1, "P2": alpha_p2},
        model_sector_angle_rad=model.alpha,
        axis_residual_rad={f: fit.rms_residual_rad for f, fit in fits.items()},
        axis_turned_rad={f: fit.turned_rad for f, fit in fits.items()},
        axis_conditioning={f: fit.singular_values[1] for f, fit in fits.items()},
        vertex_rms_m=vertex.rms_residual_m,
        vertex_max_m=vertex.max_residual_m,
        vertex_condition=vertex.condition_number,
        rest_scatter_rad=float(np.sqrt(np.mean(np.concatenate(scatter) ** 2))),
        miura_residual_rad=float(np.sqrt(np.mean(np.angle(np.exp(1j * miura)) ** 2))),
        frames=len(fold_2_1),
        rest_frames=int(np.count_nonzero(rest)),
    )
