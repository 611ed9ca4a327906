"""The suite's one palette: every view (Rerun, RViz, Foxglove, matplotlib) draws each stream in
its own fixed colour, so a reviewer reads the same colour as the same thing everywhere.

Colours are 8-bit sRGB ``(r, g, b)``; :func:`rgba_float` gives the ``std_msgs/ColorRGBA`` form
(0..1) that ``visualization_msgs/Marker`` carries. The four roles are distinct in hue and stay
distinguishable under the common colour-vision deficiencies (Okabe-Ito colours).
"""

from __future__ import annotations

RGB = tuple[int, int, int]

MEASURED: RGB = (0, 114, 178)
"""Measured (Vicon) streams: blue."""
A_PRIORI: RGB = (230, 159, 0)
"""The a-priori prediction (the model with its published hinge set): orange."""
CALIBRATED: RGB = (0, 158, 115)
"""A prediction with calibrated hinge coefficients: bluish green."""
RESIDUAL: RGB = (204, 121, 167)
"""Measured minus predicted (residuals, pose errors): reddish purple."""
SELF_FIT: RGB = (213, 94, 0)
"""A twin fitted to the very trial it is drawn with (the calibration's own fit, not a
prediction): vermillion. Beside the four roles, not one of them: it shares the warm side of the
wheel with orange and is told apart by lightness (Okabe-Ito vermillion)."""
MARKER: RGB = (230, 230, 230)
"""Raw motion-capture markers: light grey (data, not a comparison role)."""

ROLES: dict[str, RGB] = {
    "measured": MEASURED,
    "a_priori": A_PRIORI,
    "calibrated": CALIBRATED,
    "residual": RESIDUAL,
}
"""Every comparison role and its colour, in legend order."""

COLOR_NAMES: dict[RGB, str] = {
    MEASURED: "blue",
    A_PRIORI: "orange",
    CALIBRATED: "green",
    RESIDUAL: "purple",
    SELF_FIT: "vermillion",
}


def rgba_float(rgb: RGB, alpha: float = 1.0) -> tuple[float, float, float, float]:
    """``rgb`` (0..255) as the 0..1 floats of ``std_msgs/ColorRGBA``."""
    r, g, b = rgb
    return (r / 255.0, g / 255.0, b / 255.0, float(alpha))


def legend() -> str:
    """One line naming each role's colour, e.g. for a view title or a README."""
    return ", ".join(f"{role.replace('_', '-')} {COLOR_NAMES[rgb]}" for role, rgb in ROLES.items())
