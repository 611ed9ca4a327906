"""C3D import through ezc3d (the pyomeca C3D library), into a :class:`MarkerRecording`.

What is read, from the file's own parameters:

* ``POINT:LABELS`` (+ ``LABELS2``...) and the 3-D point data. Points that the file lists as model
  outputs of a non-length kind (``POINT:ANGLES``, ``FORCES``, ``MOMENTS``, ``POWERS``,
  ``SCALARS``, ``REACTIONS``) are not positions and are left out (and reported); marker and
  modelled-marker points (segment origins, centre of mass) are kept.
* ``POINT:UNITS`` (per file, or per point as NDI writes it) for the scale to metres.
* ``POINT:RATE`` (or the header's rate). Frame numbers from ``TRIAL:ACTUAL_START_FIELD`` when
  present (Vicon), else the header's first frame (ezc3d counts from 0, C3D from 1; the recording
  keeps the C3D numbering that Nexus shows). A file holding fewer frames than
  ``TRIAL:ACTUAL_END_FIELD`` declares is reported as truncated.
* A negative residual (the C3D mark of an invalid sample) makes the sample missing.
* ``POINT:X_SCREEN`` / ``Y_SCREEN``: ``Y_SCREEN`` is the lab's vertical axis (Vicon: ``+Z``).

Analog channels, force plates and ``ROTATION`` matrices are not imported (a file with rotations
but no points is refused).

ezc3d is C++ and trusts the file: a corrupt parameter section can make it abort, segfault or
allocate gigabytes. So the header is checked here first (:func:`check_header`: signature, counts
and the memory the declared points would take, at most :data:`MAX_C3D_ALLOCATION_BYTES`), and
ezc3d then parses in a forked child process limited to that much more address space and to
:func:`parse_time_limit_s` (seconds growing with the file's size); a crash, a memory fault or a
hang of the child is a :class:`MocapImportError`, never the end of the tool, and the child dies
with the tool (a killed ``vicon_import`` leaves no parser spinning: a 4 KiB corrupt file kept
ezc3d busy for more than 18 minutes).
"""

from __future__ import annotations

import ctypes
import faulthandler
import multiprocessing
import os
import resource
import signal
import struct
from pathlib import Path
from typing import Any

import ezc3d
import numpy as np

from vicon_replay.importers.marker_recording import (
    MarkerRecording,
    MocapImportError,
    metres_per_unit,
)

NON_POSITION_TYPES = ("ANGLES", "FORCES", "MOMENTS", "POWERS", "SCALARS", "REACTIONS")
"""``POINT`` parameters that list points which are not positions (deg, N, N.mm, W, ...)."""


MAX_C3D_ALLOCATION_BYTES = 4 * 2**30
"""Most memory (bytes) the declared 3-D points and analog samples of one C3D may take in ezc3d,
and the extra address space its parsing child may map."""
C3D_PARSE_TIMEOUT_S = 10.0
"""Time the ezc3d child may parse any file before it is killed (s); see :func:`parse_time_limit_s`."""
C3D_PARSE_S_PER_MIB = 1.0
"""Extra parse time per MiB of file (s): ezc3d parsed the 2.2 MiB Vicon test file in 0.5 s on
this 2-core machine at load 3, so this leaves a wide margin."""
_PR_SET_PDEATHSIG = 1  # linux/prctl.h
_BLOCK = 512
_PROCESSORS = {84: "<", 85: "<", 86: ">"}
"""Parameter-section processor byte: Intel, DEC (little-endian words), MIPS (big-endian)."""


def check_header(path: Path) -> None:
    """Refuse a file whose C3D header cannot be what ezc3d is then asked to trust.

    Checks the signature (byte 2 = 0x50), the parameter block inside the file, a known processor
    type, and that the declared points x frames (and analog samples) need at most
    :data:`MAX_C3D_ALLOCATION_BYTES` in ezc3d (8-byte values, 4 per point, 1 per sample).
    """
    size = path.stat().st_size
    with path.open("rb") as handle:
        header = handle.read(_BLOCK)
        if len(header) < _BLOCK or header[1] != 0x50:
            raise MocapImportError(
                path, "not a readable C3D file (no 512-byte header with key 0x50)"
            )
        parameter_at = (header[0] - 1) * _BLOCK
        if header[0] < 1 or parameter_at + 4 > size:
            raise MocapImportError(
                path, f"not a readable C3D file (parameter block {header[0]} outside the file)"
            )
        handle.seek(parameter_at)
        processor = handle.read(4)[3]
    if processor not in _PROCESSORS:
        raise MocapImportError(
            path, f"not a readable C3D file (processor type {processor}; expected 84, 85 or 86)"
        )
    order = _PROCESSORS[processor]
    points, analog_per_frame, first, last = struct.unpack(order + "HHHH", header[2:10])
    frames = max(0, last - first + 1)
    need = 8 * frames * (4 * points + analog_per_frame)
    if need > MAX_C3D_ALLOCATION_BYTES:
        raise MocapImportError(
            path,
            f"the header declares {points} points and {analog_per_frame} analog samples over "
            f"{frames} frames: {need / 2**30:.1f} GiB in memory, above the limit of "
            f"{MAX_C3D_ALLOCATION_BYTES / 2**30:.0f} GiB",
        )


def parse_time_limit_s(size_bytes: int) -> float:
    """How long ezc3d may parse a file of ``size_bytes`` (s)."""
    return C3D_PARSE_TIMEOUT_S + C3D_PARSE_S_PER_MIB * size_bytes / 2**20


def _parse(path: str, send: Any) -> None:
    """Child: parse with ezc3d under an address-space limit and send back what is imported."""
    faulthandler.disable()  # a crash here is reported by the parent, in one line
    # Die with the parent: a SIGKILLed vicon_import must not leave ezc3d spinning on a bad file.
    ctypes.CDLL(None, use_errno=True).prctl(_PR_SET_PDEATHSIG, signal.SIGKILL)
    with open("/proc/self/statm") as statm:
        mapped = int(statm.read().split()[0]) * os.sysconf("SC_PAGE_SIZE")
    limit = mapped + MAX_C3D_ALLOCATION_BYTES
    resource.setrlimit(resource.RLIMIT_AS, (limit, limit))
    try:
        c3d = ezc3d.c3d(path)
        data = c3d["data"]
        rotations = data.get("rotations")
        send.send(
            {
                "parameters": _plain_parameters(c3d["parameters"]),
                "header": {"points": {k: v for k, v in c3d["header"]["points"].items()
                                      if isinstance(v, (int, float))}},
                "points": data["points"],
                "residuals": data["meta_points"]["residuals"],
                "analog_channels": int(data["analogs"].shape[1]) if data["analogs"].size else 0,
                "rotations": 0 if rotations is None else int(np.size(rotations) and rotations.shape[2]),
            }
        )
    except BaseException as error:  # ezc3d's C++ exceptions come as RuntimeError, IOError...
        send.send(f"{type(error).__name__}: {' '.join(str(error).split()) or 'no detail'}")


def _plain_parameters(parameters: Any) -> dict[str, dict[str, dict[str, Any]]]:
    """Group -> name -> {"value": ...} of ezc3d's parameters, without its C++ handles."""
    return {
        group: {
            name: {"value": entry["value"]}
            for name, entry in items.items()
            if isinstance(entry, dict) and "value" in entry
        }
        for group, items in parameters.items()
        if isinstance(items, dict)
    }


def parse_isolated(path: Path) -> dict[str, Any]:
    """What ezc3d reads of ``path``, parsed in a child process (see the module docstring)."""
    context = multiprocessing.get_context("fork")
    receive, send = context.Pipe(duplex=False)
    child = context.Process(target=_parse, args=(str(path), send), daemon=True)
    child.start()
    send.close()
    limit_s = parse_time_limit_s(path.stat().st_size)
    try:
        if not receive.poll(limit_s):
            raise MocapImportError(path, f"ezc3d did not finish within {limit_s:.3g} s "
                                   "(a corrupt file?)")
        result = receive.recv()
    except EOFError:
        child.join(5.0)
        code = child.exitcode
        how = (
            f"signal {signal.Signals(-code).name}" if code is not None and code < 0
            else f"exit status {code}"
        )
        raise MocapImportError(path, f"not a readable C3D file (ezc3d crashed: {how})") from None
    finally:
        receive.close()
        if child.is_alive():
            child.kill()
        child.join(5.0)
    if isinstance(result, str):
        raise MocapImportError(path, f"not a readable C3D file ({result})")
    return result


def _value(group: dict[str, Any], name: str) -> Any:
    entry = group.get(name)
    if not isinstance(entry, dict) or "value" not in entry:
        return None
    return entry["value"]


def _strings(group: dict[str, Any], name: str) -> list[str]:
    value = _value(group, name)
    if value is None:
        return []
    return [str(v).strip() for v in np.asarray(value).reshape(-1)]


def _field(trial: dict[str, Any], name: str) -> int | None:
    """A TRIAL frame number: two 16-bit words (low, high) stored as signed integers."""
    value = _value(trial, name)
    if value is None or np.size(value) != 2:
        return None
    low, high = (int(v) & 0xFFFF for v in np.asarray(value).reshape(-1))
    return low + (high << 16)


def _labels(point: dict[str, Any], count: int) -> list[str]:
    """``LABELS`` then ``LABELS2``, ``LABELS3``... (C3D splits lists longer than 255)."""
    labels = _strings(point, "LABELS")
    extra = 2
    while len(labels) < count and _value(point, f"LABELS{extra}") is not None:
        labels += _strings(point, f"LABELS{extra}")
        extra += 1
    labels = labels[:count]
    labels += [""] * (count - len(labels))
    # Unnamed points get a name by position, so that every column stays addressable.
    return [lab or f"point_{i + 1}" for i, lab in enumerate(labels)]


def read_c3d(path: str | Path) -> MarkerRecording:
    """Read the 3-D points of a C3D file (any processor format ezc3d supports)."""
    path = Path(path)
    if not path.is_file():
        raise MocapImportError(path, "no such file")
    try:
        check_header(path)
    except (OSError, IndexError, struct.error) as error:
        raise MocapImportError(path, f"cannot read the C3D header ({error})") from error
    c3d = parse_isolated(path)
    try:
        return _recording(path, c3d)
    except MocapImportError:
        raise
    except (TypeError, ValueError, IndexError, KeyError, AttributeError, OverflowError) as error:
        reason = " ".join(str(error).split()) or "no detail"
        raise MocapImportError(
            path, f"invalid C3D parameters ({type(error).__name__}: {reason})"
        ) from error


def _recording(path: Path, c3d: dict[str, Any]) -> MarkerRecording:
    """The recording of what :func:`parse_isolated` read."""
    parameters = c3d["parameters"]
    point = parameters.get("POINT", {})
    data = c3d["points"]  # (4, M, F), units of POINT:UNITS
    n_points, n_frames = data.shape[1], data.shape[2]
    if n_points == 0:
        what = ""
        if c3d["rotations"]:
            what = f"; it holds {c3d['rotations']} ROTATION matrices, which are not markers"
        raise MocapImportError(path, f"the file has no 3-D points (POINT:USED = 0){what}")

    labels = _labels(point, n_points)
    header = c3d["header"]["points"]
    rate = _value(point, "RATE")
    rate_hz = float(np.asarray(rate).reshape(-1)[0]) if rate is not None and np.size(rate) else 0.0
    if rate_hz <= 0:
        rate_hz = float(header.get("frame_rate", 0.0))
    if not rate_hz > 0:
        raise MocapImportError(path, "no frame rate (POINT:RATE and the header rate are 0)")

    notes: list[str] = []
    defects: list[str] = []
    skipped = {kind: set(_strings(point, kind)) & set(labels) for kind in NON_POSITION_TYPES}
    skipped = {kind: names for kind, names in skipped.items() if names}
    if skipped:
        listed = ", ".join(f"{len(names)} {kind}" for kind, names in skipped.items())
        notes.append(f"left out {sum(map(len, skipped.values()))} model-output points ({listed})")
    not_positions = set().union(*skipped.values()) if skipped else set()
    keep = [i for i, lab in enumerate(labels) if lab not in not_positions]
    if not keep:
        raise MocapImportError(path, "every 3-D point is a model output; no marker positions")

    units = _strings(point, "UNITS")
    if not units:
        units = ["mm"]
        notes.append("POINT:UNITS absent; millimetres assumed (the C3D default)")
    if len(set(units)) > 1:
        raise MocapImportError(path, f"POINT:UNITS mixes units {sorted(set(units))}")
    scale = metres_per_unit(units[0], path)

    positions = np.transpose(data[:3, keep, :], (2, 1, 0)) * scale  # (F, M, 3) m
    residuals = c3d["residuals"][0][keep, :].T  # (F, M)
    positions[residuals < 0] = np.nan

    seen: dict[str, int] = {}
    kept_labels = []
    for i in keep:
        label = labels[i]
        if label in seen:
            seen[label] += 1
            defects.append(f"duplicate label {label!r} renamed {label}#{seen[label]}")
            label = f"{label}#{seen[label]}"
        else:
            seen[label] = 1
        kept_labels.append(label)

    x_screen = (_strings(point, "X_SCREEN") or [""])[0].upper()
    y_screen = (_strings(point, "Y_SCREEN") or [""])[0].upper()
    if y_screen in ("+X", "-X", "+Y", "-Y", "+Z", "-Z"):
        up_axis: str | None = y_screen
        axes = f"lab axes as recorded (POINT:X_SCREEN {x_screen or '?'}, Y_SCREEN {y_screen})"
    else:
        up_axis = None
        axes = "lab axes as recorded (POINT:X_SCREEN/Y_SCREEN absent: vertical axis unknown)"

    if c3d["analog_channels"]:
        analog_rate = _value(parameters.get("ANALOG", {}), "RATE")
        at = (
            f" at {float(np.asarray(analog_rate).reshape(-1)[0]):g} Hz"
            if np.size(analog_rate)
            else ""
        )
        notes.append(f"{c3d['analog_channels']} analog channels{at} not imported")
    manufacturer = parameters.get("MANUFACTURER", {})
    writer = _strings(manufacturer, "SOFTWARE") or _strings(manufacturer, "COMPANY")
    if writer:
        version = _strings(manufacturer, "VERSION_LABEL")
        notes.append(f"written by {' '.join(writer + version[:1])}")

    first_frame = int(header["first_frame"]) + 1  # ezc3d is 0-based, C3D frame numbers 1-based
    # ezc3d rewrites its header to the frames it could read, so a truncated file only shows
    # against TRIAL:ACTUAL_START/END_FIELD (Vicon; 32-bit, also past the header's 65535).
    trial = parameters.get("TRIAL", {})
    start_field, end_field = _field(trial, "ACTUAL_START_FIELD"), _field(trial, "ACTUAL_END_FIELD")
    if start_field is not None and end_field is not None:
        first_frame = start_field
        declared = end_field - start_field + 1
        if declared != n_frames:
            state = "truncated" if n_frames < declared else "longer than declared"
            defects.append(
                f"{state}: TRIAL declares frames {start_field}..{end_field} ({declared}), "
                f"the file holds {n_frames}"
            )
    return MarkerRecording(
        source=path,
        format="c3d",
        labels=tuple(kept_labels),
        rate_hz=rate_hz,
        frames=np.arange(first_frame, first_frame + n_frames),
        positions=positions,
        units=f"{units[0]} (POINT:UNITS)",
        axes=axes,
        up_axis=up_axis,
        subjects=tuple(_strings(parameters.get("SUBJECTS", {}), "NAMES")),
        defects=defects,
        notes=notes,
    )
