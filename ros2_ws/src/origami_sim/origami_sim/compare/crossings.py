"""Exact instants: threshold crossings between samples (ROS-free).

A sampled trajectory says where it was at each frame, not when it crossed a threshold. These
functions give the crossing instant by linear interpolation between the two samples that
bracket it (measured streams), or by root finding on a callable dense output (predictions: an
integrator's interpolant), and always report the frame period as the resolution of a measured
instant.

- :func:`band_entry`: when a straight segment between two samples first comes within ``band``
  of ``target``; a swing through the whole band between two samples (-5.4 deg then +5.2 deg
  with a 5 deg band) is found, not missed.
- :func:`band_intervals`: every stretch inside the band, with its entry and exit instants; a
  stretch shorter than one frame period (a swing-through, a bounce) is flagged.
- :func:`level_crossings`: every instant a trajectory crosses a level (either direction).
- :func:`dense_band_entry`: the first entry from a dense output, refined with Brent's method
  on a grid of ``substeps`` per frame, so an excursion shorter than a frame is found too.

Times are in any one unit (s or ns; the results use the same); values in any one unit.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray
from scipy.optimize import brentq

FloatArray = NDArray[np.float64]


@dataclass(frozen=True)
class Crossing:
    """One crossing instant.

    Attributes:
        time: The instant (the unit of the input times).
        after_index: Index of the sample just before (or at) the instant.
        direction: +1 crossing upwards (or entering a band), -1 downwards (or leaving it).
        resolution: The frame period: how far apart the samples that bracket it are.
        method: ``"sample"`` (at a sample), ``"interpolated"`` or ``"dense"``.
    """

    time: float
    after_index: int
    direction: int
    resolution: float
    method: str


@dataclass(frozen=True)
class BandInterval:
    """A stretch of a trajectory inside ``|value - target| <= band``.

    Attributes:
        entry: When it came in (a :class:`Crossing`, ``direction`` +1).
        exit: When it left, or ``None`` while still inside at the last sample.
        shorter_than_frame: The stretch lasted less than one frame period: an event the samples
            alone would not show (a swing-through, a bounce).
    """

    entry: Crossing
    exit: Crossing | None
    shorter_than_frame: bool

    @property
    def duration(self) -> float:
        """Exit minus entry (inf while still inside)."""
        return np.inf if self.exit is None else self.exit.time - self.entry.time


def _period(times: FloatArray) -> float:
    if times.size < 2:
        return np.nan
    return float(np.median(np.diff(times)))


def band_entry(t0: float, y0: float, t1: float, y1: float, band: float) -> float | None:
    """When the segment between two samples of ``value - target`` first has ``|.| <= band``.

    Returns ``t0`` when already inside, ``None`` when the segment stays outside; a segment from
    one side of the band to the other (a swing-through) enters at the near edge.
    """
    if abs(y0) <= band:
        return t0
    edge = band if y0 > band else -band
    if (y0 > band and y1 > band) or (y0 < -band and y1 < -band):
        return None
    return t0 + (y0 - edge) / (y0 - y1) * (t1 - t0)


def _segment_exit(t0: float, y0: float, t1: float, y1: float, band: float) -> float | None:
    """First instant after t0 the segment (inside at t0) leaves [-band, band], if it does."""
    if abs(y1) <= band:
        return None
    edge = band if y1 > band else -band
    return t0 + (edge - y0) / (y1 - y0) * (t1 - t0)


def band_intervals(
    times: FloatArray, values: FloatArray, target: float, band: float
) -> list[BandInterval]:
    """Every stretch within ``band`` of ``target``, instants interpolated between samples.

    NaN samples are skipped (the segment bridges them). A stretch entered and left between
    the same two samples is kept and flagged ``shorter_than_frame``.
    """
    t = np.asarray(times, dtype=np.float64)
    y = np.asarray(values, dtype=np.float64) - target
    keep = np.isfinite(t) & np.isfinite(y)
    index = np.flatnonzero(keep)
    t, y = t[keep], y[keep]
    period = _period(t)
    out: list[BandInterval] = []
    if t.size == 0:
        return out
    inside = abs(y[0]) <= band
    entry = Crossing(float(t[0]), int(index[0]), 1, period, "sample") if inside else None
    for k in range(t.size - 1):
        t0, y0, t1, y1 = float(t[k]), float(y[k]), float(t[k + 1]), float(y[k + 1])
        if inside:
            leave = _segment_exit(t0, y0, t1, y1, band)
            if leave is None:
                continue
            assert entry is not None
            out.append(_interval(entry, Crossing(leave, int(index[k]), -1, period,
                                                 "interpolated"), period))
            inside, entry = False, None
            continue
        come = band_entry(t0, y0, t1, y1, band)
        if come is None:
            continue
        entry = Crossing(come, int(index[k]), 1, period, "interpolated")
        if abs(y1) <= band:
            inside = True
            continue
        # Through the whole band between two samples: in at one edge, out at the other.
        far = -band if y0 > band else band
        leave = t0 + (y0 - far) / (y0 - y1) * (t1 - t0)
        out.append(_interval(entry, Crossing(leave, int(index[k]), -1, period,
                                             "interpolated"), period))
        entry = None
    if inside and entry is not None:
        out.append(BandInterval(entry, None, False))
    return out


def _interval(entry: Crossing, exit_: Crossing, period: float) -> BandInterval:
    return BandInterval(entry, exit_, bool(exit_.time - entry.time < period))


def level_crossings(times: FloatArray, values: FloatArray, level: float) -> list[Crossing]:
    """Every instant the trajectory crosses ``level``, linearly interpolated (NaN skipped).

    A sample exactly at the level counts once, with the direction of the move through it.
    """
    t = np.asarray(times, dtype=np.float64)
    y = np.asarray(values, dtype=np.float64) - level
    keep = np.isfinite(t) & np.isfinite(y)
    index = np.flatnonzero(keep)
    t, y = t[keep], y[keep]
    period = _period(t)
    out = []
    for k in range(t.size - 1):
        y0, y1 = y[k], y[k + 1]
        if y0 == 0.0:
            continue  # counted when it arrived at the level
        if y1 == 0.0:
            time, method = float(t[k + 1]), "sample"
        elif (y0 < 0.0) != (y1 < 0.0):
            time = float(t[k] + y0 / (y0 - y1) * (t[k + 1] - t[k]))
            method = "interpolated"
        else:
            continue
        out.append(Crossing(time, int(index[k]), 1 if y1 > y0 else -1, period, method))
    return out


def first_band_entry(
    times: FloatArray, values: FloatArray, target: float, band: float, start: float = -np.inf
) -> Crossing | None:
    """The first entry into the band at or after ``start`` (see :func:`band_intervals`)."""
    for interval in band_intervals(times, values, target, band):
        end = interval.exit.time if interval.exit is not None else np.inf
        if end >= start:
            if interval.entry.time >= start:
                return interval.entry
            period = interval.entry.resolution
            return Crossing(float(start), interval.entry.after_index, 1, period, "sample")
    return None


def dense_band_entry(
    dense: Callable[[float], float],
    start: float,
    stop: float,
    target: float,
    band: float,
    frame_period: float,
    substeps: int = 16,
) -> Crossing | None:
    """First instant in [start, stop] with ``|dense(t) - target| <= band``, from a dense output.

    The interval is scanned on a grid of ``frame_period / substeps`` (so an excursion into the
    band lasting longer than that is found even between two frames) and the entry is refined
    with Brent's method to the solver's tolerance. ``resolution`` is the frame period.
    """
    if not stop > start or not frame_period > 0.0 or substeps < 1:
        raise ValueError(
            f"need stop > start, frame_period > 0 and substeps >= 1 (got {start}, {stop}, "
            f"{frame_period}, {substeps})"
        )
    step = frame_period / substeps
    grid = np.append(np.arange(start, stop, step), stop)

    def excess(t: float) -> float:
        return abs(float(dense(t)) - target) - band

    if excess(float(grid[0])) <= 0.0:
        return Crossing(float(grid[0]), 0, 1, frame_period, "dense")
    for k in range(1, grid.size):
        if excess(float(grid[k])) <= 0.0:
            root = brentq(excess, float(grid[k - 1]), float(grid[k]), xtol=1e-12 * max(1.0, abs(stop)))
            after = int((root - start) // frame_period)
            return Crossing(float(root), after, 1, frame_period, "dense")
    return None
