"""Diagnostics of a calibration: PNG plots (matplotlib, Agg) and a Rerun recording of the fit.

PNGs: ``fit_<trial>.png`` (theta1 and the Kapton fold angles, measured vs calibrated vs
a-priori, deg, with the prediction band of a held-out trial when given), ``residuals.png``
(normalised residuals per trial over time), ``correlation.png`` (the parameter correlation
matrix), ``corner.png`` (the posterior, when MCMC ran).

Rerun (``calibration.rrd``): timeline ``t_since_release`` (s); ``/trials/<trial>/<state>/<twin>``
scalars in deg for ``measured``, ``calibrated``, ``apriori`` (one colour each) and
``/trials/<trial>/residual/theta1`` (deg); ``/parameters`` a text table of the estimates.
"""

from __future__ import annotations

import uuid
from collections.abc import Mapping, Sequence
from pathlib import Path

import matplotlib
import numpy as np

matplotlib.use("Agg")
import matplotlib.pyplot as plt
from origami_msgs_py import contract, palette

from origami_twin.calibration.fit import FitResult
from origami_twin.calibration.twin import SimulatedTrial
from origami_twin.calibration.uncertainty import Uncertainty

COLOURS = {"measured": palette.MEASURED, "calibrated": palette.SELF_FIT,
           "apriori": palette.A_PRIORI, "held_out": palette.CALIBRATED}
"""One colour per twin (RGB 0-255, the suite's palette), in the PNGs and the Rerun recording:
the fit to the trials themselves is the palette's self-fit colour, a prediction of a trial the
fit has not seen its calibrated colour."""
PLOTTED = ("fold_4_3/theta1", "fold_2_1/angle", "fold_1_4/angle", "fold_3_2/angle")


def _rgb(name: str) -> tuple[float, float, float]:
    r, g, b = COLOURS[name]
    return r / 255, g / 255, b / 255


def plot_trials(out_dir: Path, result: FitResult,
                others: Mapping[str, Sequence[SimulatedTrial]] | None = None,
                bands: Mapping[str, np.ndarray] | None = None) -> list[Path]:
    """``fit_<trial>.png`` per trial: measured vs calibrated (and ``others``: twin -> sims)."""
    out_dir.mkdir(parents=True, exist_ok=True)
    paths = []
    pb = result.problem
    for i, trial in enumerate(pb.trials):
        fig, axes = plt.subplots(len(PLOTTED), 1, figsize=(8, 9), sharex=True)
        window = (trial.t >= -pb.settings.pre_release_s) & (trial.t <= pb.windows[i])
        for ax, name in zip(axes, PLOTTED, strict=True):
            j = contract.HINGE_STATES.index(name)
            ax.plot(trial.t[window], np.degrees(trial.measured[window, j]), ".", ms=3,
                    color=_rgb("measured"), label="measured")
            ax.plot(trial.t[window], np.degrees(result.sims[i].states[window, j]), "-",
                    color=_rgb("calibrated"), label="calibrated")
            for twin, sims in (others or {}).items():
                ax.plot(trial.t[window], np.degrees(sims[i].states[window, j]), "--",
                        color=_rgb(twin), label=twin)
            if bands and trial.name in bands and j == 0:
                b = np.degrees(bands[trial.name][window])
                ax.fill_between(trial.t[window], b[:, 0], b[:, 1], color=_rgb("held_out"),
                                alpha=0.3, label="95 % band")
            ax.set_ylabel(f"{name} (deg)")
            ax.grid(alpha=0.3)
        axes[0].legend(fontsize=8)
        axes[-1].set_xlabel("time since the detected release (s)")
        fig.suptitle(f"{trial.name}: calibrated twin vs measured")
        fig.tight_layout()
        path = out_dir / f"fit_{trial.name}.png"
        fig.savefig(path, dpi=110)
        plt.close(fig)
        paths.append(path)
    return paths


def plot_residuals(out_dir: Path, result: FitResult) -> Path:
    """``residuals.png``: theta1 residual (deg) of every trial over time."""
    fig, ax = plt.subplots(figsize=(8, 4))
    pb = result.problem
    for i, trial in enumerate(pb.trials):
        window = (trial.t >= -pb.settings.pre_release_s) & (trial.t <= pb.windows[i])
        ax.plot(trial.t[window], np.degrees(result.sims[i].states[window, 0]
                                            - trial.measured[window, 0]), lw=1, label=trial.name)
    ax.set_xlabel("time since the detected release (s)")
    ax.set_ylabel("theta1 predicted - measured (deg)")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7)
    fig.tight_layout()
    path = out_dir / "residuals.png"
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def plot_correlation(out_dir: Path, unc: Uncertainty) -> Path:
    """``correlation.png``: the parameter correlation matrix (unidentifiable labels marked)."""
    labels = [e.label + ("  (unidentifiable)" if not e.identifiable else "") for e in unc.estimates]
    n = len(labels)
    fig, ax = plt.subplots(figsize=(2 + 0.35 * n, 1.5 + 0.35 * n))
    im = ax.imshow(unc.correlation, cmap="RdBu_r", vmin=-1, vmax=1)
    ax.set_xticks(range(n), labels, rotation=90, fontsize=6)
    ax.set_yticks(range(n), labels, fontsize=6)
    fig.colorbar(im, ax=ax, label="correlation")
    fig.tight_layout()
    path = out_dir / "correlation.png"
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def plot_corner(out_dir: Path, samples: np.ndarray, labels: Sequence[str]) -> Path:
    """``corner.png``: the MCMC posterior (display units)."""
    import corner

    fig = corner.corner(samples, labels=list(labels), show_titles=True, title_fmt=".3g")
    path = out_dir / "corner.png"
    fig.savefig(path, dpi=90)
    plt.close(fig)
    return path


def record_rerun(path: Path, result: FitResult, unc: Uncertainty,
                 others: Mapping[str, Sequence[SimulatedTrial]] | None = None) -> Path:
    """Write the Rerun recording of the fit (see the module docstring)."""
    import rerun as rr

    from origami_twin.calibration.outputs import format_parameters

    rec = rr.RecordingStream("origami_twin_calibration", recording_id=uuid.uuid4())
    rec.save(str(path))
    pb = result.problem
    twins = {"calibrated": result.sims, **(others or {})}
    for i, trial in enumerate(pb.trials):
        keep = (trial.t >= -pb.settings.pre_release_s) & (trial.t <= pb.windows[i])
        times = rr.TimeColumn("t_since_release", duration=trial.t[keep])
        for name in PLOTTED:
            j = contract.HINGE_STATES.index(name)
            for twin, data in (("measured", trial.measured), *((k, v[i].states) for k, v in
                                                               twins.items())):
                entity = f"/trials/{trial.name}/{name}/{twin}"
                rec.log(entity, rr.SeriesLines(colors=[COLOURS.get(twin, (127, 127, 127))],
                                               names=twin), static=True)
                rec.send_columns(entity, indexes=[times],
                                 columns=rr.Scalars.columns(scalars=np.degrees(data[keep, j])))
        rec.send_columns(f"/trials/{trial.name}/residual/theta1", indexes=[times],
                         columns=rr.Scalars.columns(scalars=np.degrees(
                             result.sims[i].states[keep, 0] - trial.measured[keep, 0])))
    rec.log("/parameters", rr.TextDocument(format_parameters(unc)), static=True)
    rec.flush(timeout_sec=10.0)
    rec.disconnect()
    return path
