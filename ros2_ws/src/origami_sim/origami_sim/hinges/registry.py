"""Named hinge sets for fold 4-3 and the one entry point that turns a name or a file into a model.

The sets are listed in ``coefficients/hinge_sets.yaml`` (packaged data). ``physical`` is the
default: the law a user should trust for a new run (see the README and the energy budget);
the paper's published sets are one name away (``published-A1-rad``, ...).
"""

from dataclasses import dataclass
from pathlib import Path
from typing import Any

from origami_sim.hinges.base import HingeModel
from origami_sim.hinges.loader import (
    COEFFICIENT_DIR,
    HingeFileError,
    load_hinge_file,
    model_from_laws,
    read_yaml,
)

REGISTRY_FILE = COEFFICIENT_DIR / "hinge_sets.yaml"
_VARIANTS = ("1dof", "4dof", "any")


@dataclass(frozen=True)
class HingeSetInfo:
    """One registered hinge set."""

    name: str
    description: str
    variant: str
    """Multibody variant it is meant for: ``1dof``, ``4dof`` or ``any``."""
    published: bool
    """True for the paper's coefficient sets (reproduction runs)."""
    laws: tuple[dict[str, Any], ...]


def _registry() -> tuple[str, dict[str, HingeSetInfo]]:
    data = read_yaml(REGISTRY_FILE)
    where = str(REGISTRY_FILE)
    sets: dict[str, HingeSetInfo] = {}
    for name, entry in data.get("sets", {}).items():
        try:
            info = HingeSetInfo(name, str(entry["description"]), str(entry["variant"]),
                                bool(entry["published"]), tuple(entry["laws"]))
        except (KeyError, TypeError) as err:
            raise HingeFileError(f"{where}: set {name!r} lacks {err}") from err
        if info.variant not in _VARIANTS:
            raise HingeFileError(f"{where}: set {name!r}: variant must be one of {_VARIANTS}")
        sets[name] = info
    default = data.get("default")
    if default not in sets:
        raise HingeFileError(f"{where}: default {default!r} is not a listed set")
    return default, sets


def default_hinge_set() -> str:
    """Name of the default hinge set (``physical``)."""
    return _registry()[0]


def hinge_sets() -> dict[str, HingeSetInfo]:
    """All registered hinge sets by name, in file order."""
    return _registry()[1]


def load_hinge_model(name_or_path: str | Path, reading: str | None = None) -> HingeModel:
    """A hinge model, in SI, from a registered set name or a coefficient file.

    Args:
        name_or_path: a hinge-set name (:func:`hinge_sets`), the stem of a packaged
            coefficient file (``table_a1``), or the path of any coefficient file (for example
            one written by ``hinge_fit``).
        reading: reading of a single-law file (ignored for sets, which name their readings).

    Raises:
        HingeFileError: unknown name, unreadable file, unknown unit or missing key; the message
            names the file and the reason.
    """
    text = str(name_or_path)
    sets = hinge_sets()
    if text in sets and reading is None:
        return model_from_laws(list(sets[text].laws), COEFFICIENT_DIR,
                               f"{REGISTRY_FILE}: set {text!r}", text)
    path = Path(text)
    if not path.exists() and (COEFFICIENT_DIR / f"{text}.yaml").exists():
        path = COEFFICIENT_DIR / f"{text}.yaml"
    if not path.exists():
        raise HingeFileError(
            f"{text!r} is neither a hinge set ({', '.join(sets)}) nor an existing file"
        )
    return load_hinge_file(path, reading)
