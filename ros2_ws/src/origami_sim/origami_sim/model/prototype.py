"""The prototype model file: loader, geometry, mass properties from parts, hinge frames.

:func:`load_model` reads ``prototype.yaml`` (or any file of the same layout; its comments
define the pattern frame, the fold rays and the hinge frames A0/A1) into a :class:`PrototypeModel`,
whose :meth:`PrototypeModel.system` packs the multibody system of one variant with given hinge
laws. Bodies are ordered ``BODIES = (P4, P1, P2, P3)``: root P4, tree P4->P1 (fold 1-4),
P1->P2 (fold 2-1), P4->P3 (fold 4-3); the loop is cut at fold 3-2 (P2 -> P3).
"""

from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
import yaml

from origami_sim.dynamics.spatial import spatial_inertia
from origami_sim.dynamics.system import System, pack_system
from origami_sim.hinges.base import HingeModel

DEFAULT_MODEL = Path(__file__).with_name("prototype.yaml")
PANELS = ("P1", "P2", "P3", "P4")
BODIES = ("P4", "P1", "P2", "P3")
"""Body order of the packed system (index 0 is the free-floating root)."""
TREE_FOLDS = ("fold_1_4", "fold_2_1", "fold_4_3")
"""Tree joint of bodies 1, 2, 3 (hinge indices 0, 1, 2)."""
CUT_FOLD = "fold_3_2"
"""The cut joint (hinge index 3)."""
HINGES = (*TREE_FOLDS, CUT_FOLD)
HINGE_COMPONENTS = ("theta1", "theta2", "theta3", "delta1", "delta2", "delta3")
"""Names of the six hinge-state components (rad, rad, rad, m, m, m)."""


MAX_MODEL_FILE_BYTES = 4 * 2**20
"""Largest model file parsed (bytes); the shipped one is about 8 kB."""


class ModelFileError(ValueError):
    """A model file is missing a key or holds an invalid value."""


@dataclass(frozen=True)
class Frame:
    """A hinge frame: axes (columns a01, a02, a03) and origin in the pattern frame (m)."""

    rot: np.ndarray
    origin: np.ndarray


@dataclass(frozen=True)
class Variant:
    """One fold-4-3 variant: its free hinge components and its A0 offset from the fold line."""

    name: str
    description: str
    free: tuple[int, ...]
    a0_offset: np.ndarray
    """[a02, a03] components (m) of the A0 origin relative to the fold line."""


@dataclass(frozen=True)
class PanelMass:
    """Mass properties of one panel body about the vertex, pattern frame."""

    mass: float
    com: np.ndarray
    inertia_com: np.ndarray
    spatial: np.ndarray


@dataclass
class PrototypeModel:
    """The prototype: geometry parameters, hinge frames, mass properties, variants, presets."""

    name: str
    source: Path
    alpha: float
    """Sector angle (rad)."""
    fold_length: float
    thickness: float
    outlines: dict[str, np.ndarray]
    """Panel polygons [k, 2] in the pattern frame (m)."""
    folds: dict[str, dict[str, Any]]
    parts: dict[str, Any]
    tape_along_fold: float
    variants: dict[str, Variant]
    presets: dict[str, dict[str, Any]]
    masses: dict[str, PanelMass] = field(default_factory=dict)

    def ray(self, fold: str) -> np.ndarray:
        """Unit vector (pattern frame) along a fold ray, away from the vertex."""
        spec = str(self.folds[fold]["ray"]).replace(" ", "")
        angles = {"0": 0.0, "180": np.pi, "+alpha": self.alpha, "-alpha": -self.alpha}
        if spec not in angles:
            raise ModelFileError(f"{self.source}: fold {fold}: ray must be one of {list(angles)}")
        a = angles[spec]
        return np.array([np.cos(a), np.sin(a), 0.0])

    def hinge_frame(self, fold: str, variant: str = "4dof") -> Frame:
        """The A0 frame of a fold (= A1 when deployed), in the pattern frame."""
        a1 = self.folds[fold]["axis_sign"] * self.ray(fold)
        a2 = np.array([0.0, 0.0, 1.0])
        rot = np.column_stack([a1, a2, np.cross(a1, a2)])
        origin = np.zeros(3)
        if fold == "fold_4_3":
            off = self.variant(variant).a0_offset
            origin = self.tape_along_fold * self.ray(fold) + rot[:, 1] * off[0] + rot[:, 2] * off[1]
        return Frame(rot, origin)

    def variant(self, name: str) -> Variant:
        """A variant by name, with a clear error for unknown names."""
        if name not in self.variants:
            raise ModelFileError(
                f"{self.source}: unknown variant {name!r}; have {list(self.variants)}"
            )
        return self.variants[name]

    def system(
        self,
        variant: str,
        hinge_laws: Mapping[str, HingeModel | None] | None = None,
        gravity: np.ndarray | None = None,
        offload_anchor: np.ndarray | None = None,
        offload_tension: np.ndarray | None = None,
    ) -> System:
        """The packed multibody system of a variant.

        Args:
            variant: "1dof" or "4dof" (or another variant of the file).
            hinge_laws: fold name (``HINGES``) -> hinge model; missing folds are law-free (the
                paper's ideal Kapton folds).
            gravity: world gravity (m/s²), default none (free-floating).
            offload_anchor, offload_tension: per body in ``BODIES`` order (m, N), default none.
        """
        laws = dict(hinge_laws or {})
        unknown = set(laws) - set(HINGES)
        if unknown:
            raise ValueError(f"hinge laws for unknown folds {sorted(unknown)}; folds are {HINGES}")
        parent = [-1, 0, 1, 0]
        frames = {f: self.hinge_frame(f, variant) for f in HINGES}
        poses = [(np.eye(3), np.zeros(3))] + [(frames[f].rot, frames[f].origin) for f in TREE_FOLDS]
        free = [(), (0,), (0,), self.variant(variant).free]
        body_mass = [self.masses[b] for b in BODIES]
        packs = [(laws.get(f) or HingeModel()).pack() for f in HINGES]
        cut_frame = (frames[CUT_FOLD].rot, frames[CUT_FOLD].origin)
        return pack_system(
            parent,
            poses,
            poses,
            free,
            [m.spatial for m in body_mass],
            [m.mass for m in body_mass],
            [m.com for m in body_mass],
            packs,
            cut=(BODIES.index("P2"), BODIES.index("P3"), cut_frame, cut_frame, self.fold_length),
            gravity=gravity,
            offload_anchor=offload_anchor,
            offload_tension=offload_tension,
        )

    @property
    def total_mass(self) -> float:
        """Total mass of the four panel bodies (kg)."""
        return float(sum(m.mass for m in self.masses.values()))


def _polygon_moments(poly: np.ndarray) -> tuple[float, np.ndarray, np.ndarray]:
    """Area (m²), centroid (m) and [Sxx, Syy, Sxy] second moments about the centroid (m⁴)."""
    x, y = poly[:, 0], poly[:, 1]
    xn, yn = np.roll(x, -1), np.roll(y, -1)
    cross = x * yn - xn * y
    area = cross.sum() / 2.0
    if area <= 0:
        raise ModelFileError("panel outline must be counter-clockwise with positive area")
    cx = ((x + xn) * cross).sum() / (6 * area)
    cy = ((y + yn) * cross).sum() / (6 * area)
    sxx = ((y**2 + y * yn + yn**2) * cross).sum() / 12 - area * cy**2  # int y² dA
    syy = ((x**2 + x * xn + xn**2) * cross).sum() / 12 - area * cx**2  # int x² dA
    sxy = ((x * yn + 2 * x * y + 2 * xn * yn + xn * y) * cross).sum() / 24 - area * cx * cy
    return area, np.array([cx, cy, 0.0]), np.array([sxx, syy, sxy])


def _panel_mass(poly: np.ndarray, mass: float, thickness: float) -> tuple[np.ndarray, np.ndarray]:
    """CoM and CoM inertia (kg·m²) of a uniform plate of outline ``poly``."""
    area, c, (sxx, syy, sxy) = _polygon_moments(poly)
    rho = mass / area
    t2 = mass * thickness**2 / 12.0
    inertia = np.array(
        [
            [rho * sxx + t2, -rho * sxy, 0.0],
            [-rho * sxy, rho * syy + t2, 0.0],
            [0.0, 0.0, rho * (sxx + syy)],
        ]
    )
    return c, inertia


def _combine(parts: list[tuple[float, np.ndarray, np.ndarray]]) -> PanelMass:
    """Lump (mass, com, inertia about own CoM) parts into one body (parallel-axis theorem)."""
    m = sum(p[0] for p in parts)
    c = sum(p[0] * p[1] for p in parts) / m
    inertia = np.zeros((3, 3))
    for mi, ci, Ii in parts:
        d = ci - c
        inertia += Ii + mi * ((d @ d) * np.eye(3) - np.outer(d, d))
    return PanelMass(m, c, inertia, spatial_inertia(m, c, inertia))


def _get(d: Mapping[str, Any], key: str, where: str, source: Path) -> Any:
    if key not in d:
        raise ModelFileError(f"{source}: missing key {where}{key}")
    return d[key]


def load_model(path: str | Path | None = None, **overrides: float) -> PrototypeModel:
    """Load and validate a model file (default: the shipped ``prototype.yaml``).

    Args:
        path: YAML model file (at most :data:`MAX_MODEL_FILE_BYTES`).
        overrides: geometry overrides in SI, e.g. ``alpha=np.radians(55)`` (rad),
            ``fold_length`` (m), ``thickness`` (m).

    Raises:
        ModelFileError: An unreadable file, a missing key, a value of the wrong kind, or a
            physically impossible model (see :func:`validate_mass_properties`).
        TypeError: An unknown override name (a programming error, not a file error).
    """
    if unknown := set(overrides) - {"alpha", "fold_length", "thickness"}:
        raise TypeError(f"unknown model overrides {sorted(unknown)}")
    source = Path(path) if path is not None else DEFAULT_MODEL
    return model_from_document(read_model_document(source), source, **overrides)


def read_model_document(source: Path) -> Any:
    """The parsed YAML of a model file, not yet validated (:func:`model_from_document`).

    Raises:
        ModelFileError: A file above :data:`MAX_MODEL_FILE_BYTES`, unreadable, or not YAML.
    """
    try:
        if (size := source.stat().st_size) > MAX_MODEL_FILE_BYTES:
            raise ModelFileError(f"{source}: {size} bytes; the limit is {MAX_MODEL_FILE_BYTES}")
        # libyaml's parser (the same safe constructor): 10x pure Python's, which was most of a
        # sweep row's set-up when every row varies the model
        return yaml.load(source.read_text(encoding="utf-8"), Loader=yaml.CSafeLoader)
    except (OSError, UnicodeDecodeError, yaml.YAMLError, RecursionError) as exc:
        reason = " ".join(str(exc).split()) or type(exc).__name__
        raise ModelFileError(f"{source}: cannot read model file: {reason}") from exc


def model_from_document(doc: Any, source: Path, **overrides: float) -> PrototypeModel:
    """Validate a parsed model document, as :func:`load_model` does for a file's.

    For a document built in memory (a sweep's model file with its row's values assigned):
    ``source`` names the file it came from in every message.

    Raises:
        ModelFileError: As :func:`load_model`, for the document's content.
    """
    try:
        model = _parse_model(doc, source, dict(overrides))
    except ModelFileError:
        raise
    except (KeyError, TypeError, ValueError, AttributeError, IndexError, OverflowError) as exc:
        reason = " ".join(str(exc).split()) or "no detail"
        raise ModelFileError(f"{source}: invalid model file: {type(exc).__name__}: {reason}") from exc
    validate_mass_properties(model)
    return model


def validate_mass_properties(model: PrototypeModel) -> None:
    """Refuse a physically impossible model: every length, angle and mass finite, panel masses
    and lengths positive, point masses non-negative, every inertia symmetric positive definite.
    """
    source = model.source
    numbers = {
        "sector angle (rad)": model.alpha,
        "fold length (m)": model.fold_length,
        "thickness (m)": model.thickness,
        "tape hinge position (m)": model.tape_along_fold,
    }
    for what, value in numbers.items():
        if not np.isfinite(value):
            raise ModelFileError(f"{source}: {what} is not finite ({value!r})")
    parts = model.parts
    for key in ("hinge_plate_mass_kg", "tape_mass_kg"):
        value = float(parts[key])
        if not (np.isfinite(value) and value >= 0):
            raise ModelFileError(f"{source}: parts.{key} must be finite and >= 0, got {value!r}")
    for key in ("tape_positions_along_fold_m", "plate_offset_from_fold_m"):
        if not np.all(np.isfinite(np.asarray(parts[key], float))):
            raise ModelFileError(f"{source}: parts.{key} must be finite numbers")
    for panel, outline in model.outlines.items():
        if not np.all(np.isfinite(outline)):
            raise ModelFileError(f"{source}: outline of {panel} holds a non-finite coordinate")
    for panel, props in model.masses.items():
        if not (np.isfinite(props.mass) and props.mass > 0):
            raise ModelFileError(
                f"{source}: parts.panel_mass_kg.{panel} must be finite and > 0 kg, "
                f"got {props.mass!r}"
            )
        inertia = props.inertia_com
        if not (np.all(np.isfinite(inertia)) and np.all(np.isfinite(props.com))):
            raise ModelFileError(f"{source}: {panel}: non-finite mass properties")
        if not np.allclose(inertia, inertia.T, rtol=1e-9, atol=1e-15):
            raise ModelFileError(f"{source}: {panel}: inertia is not symmetric")
        smallest = float(np.linalg.eigvalsh(inertia)[0])
        if not smallest > 0:
            raise ModelFileError(
                f"{source}: {panel}: inertia about the centre of mass is not positive definite "
                f"(smallest principal moment {smallest:.3g} kg m^2)"
            )


def _parse_model(doc: Any, source: Path, overrides: dict[str, float]) -> PrototypeModel:
    """The model of a parsed YAML document (raises plain exceptions on wrong value kinds)."""
    if not isinstance(doc, dict):
        raise ModelFileError(f"{source}: top level must be a mapping")
    geo = _get(doc, "geometry", "", source)
    alpha = float(
        overrides.pop("alpha", np.radians(_get(geo, "sector_angle_alpha_deg", "geometry.", source)))
    )
    fold_length = float(
        overrides.pop("fold_length", _get(geo, "fold_edge_length_m", "geometry.", source))
    )
    thickness = float(
        overrides.pop("thickness", _get(geo, "panel_thickness_m", "geometry.", source))
    )
    if not (0 < alpha < np.pi / 2 + 1e-12 and 0 < fold_length < np.inf and 0 < thickness < np.inf):
        raise ModelFileError(f"{source}: need 0 < alpha <= 90 deg, positive finite lengths")
    folds = _get(doc, "folds", "", source)
    for f in HINGES:
        spec = _get(folds, f, "folds.", source)
        if spec.get("axis_sign") not in (1, -1):
            raise ModelFileError(f"{source}: folds.{f}.axis_sign must be 1 or -1")
    variants = {}
    for name, spec in _get(doc, "variants", "", source).items():
        free = tuple(
            HINGE_COMPONENTS.index(c)
            for c in _get(spec, "fold_4_3_free", f"variants.{name}.", source)
        )
        off = np.asarray(_get(spec, "a0_offset_mm", f"variants.{name}.", source), float) * 1e-3
        if 0 not in free or off.shape != (2,):
            raise ModelFileError(f"{source}: variants.{name}: theta1 must be free, offset 2 values")
        variants[str(name)] = Variant(str(name), str(spec.get("description", "")), free, off)
    model = PrototypeModel(
        name=str(doc.get("name", source.stem)),
        source=source,
        alpha=alpha,
        fold_length=fold_length,
        thickness=thickness,
        outlines={},
        folds=folds,
        parts=_get(doc, "parts", "", source),
        tape_along_fold=float(
            _get(_get(doc, "tape_hinge", "", source), "along_fold_m", "tape_hinge.", source)
        ),
        variants=variants,
        presets=_get(doc, "initial_states", "", source),
    )
    model.outlines = _outlines(model, geo, source)
    model.masses = _mass_properties(model, source)
    return model


def _outlines(model: PrototypeModel, geo: Mapping[str, Any], source: Path) -> dict[str, np.ndarray]:
    if "panel_outlines_m" in geo:
        out = {p: np.asarray(geo["panel_outlines_m"][p], float) for p in PANELS}
        if any(o.ndim != 2 or o.shape[1] != 2 or len(o) < 3 for o in out.values()):
            raise ModelFileError(f"{source}: panel_outlines_m polygons need >= 3 [x, y] points")
        return out
    if geo.get("panel_outline", "parallelogram") != "parallelogram":
        raise ModelFileError(f"{source}: geometry.panel_outline must be 'parallelogram'")
    L = model.fold_length
    bounds = {
        "P1": ("fold_1_4", "fold_2_1"),
        "P2": ("fold_2_1", "fold_3_2"),
        "P3": ("fold_3_2", "fold_4_3"),
        "P4": ("fold_4_3", "fold_1_4"),
    }
    out = {}
    for panel, (f0, f1) in bounds.items():
        u0, u1 = model.ray(f0)[:2] * L, model.ray(f1)[:2] * L
        out[panel] = np.array([[0.0, 0.0], u0, u0 + u1, u1])  # counter-clockwise
    return out


def _mass_properties(model: PrototypeModel, source: Path) -> dict[str, PanelMass]:
    parts = model.parts
    panel_mass = _get(parts, "panel_mass_kg", "parts.", source)
    lump = float(_get(parts, "hinge_plate_mass_kg", "parts.", source)) + 0.5 * float(
        _get(parts, "tape_mass_kg", "parts.", source)
    )
    along = [float(s) for s in _get(parts, "tape_positions_along_fold_m", "parts.", source)]
    offset = float(_get(parts, "plate_offset_from_fold_m", "parts.", source))
    frame = model.hinge_frame("fold_4_3", "1dof")
    into_p3 = frame.rot[:, 2]  # a03 points from P4 into P3
    out = {}
    for panel in PANELS:
        m = float(_get(panel_mass, panel, "parts.panel_mass_kg.", source))
        c, inertia = _panel_mass(model.outlines[panel], m, model.thickness)
        items = [(m, c, inertia)]
        if panel in ("P3", "P4"):
            side = 1.0 if panel == "P3" else -1.0
            for s in along:
                point = s * model.ray("fold_4_3") + side * offset * into_p3
                items.append((lump, point, np.zeros((3, 3))))
        out[panel] = _combine(items)
    return out
