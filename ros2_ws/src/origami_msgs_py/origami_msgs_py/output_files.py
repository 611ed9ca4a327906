"""The one output policy of the suite: what a tool may replace, how it writes, how it fails.

Every tool writes its outputs through this module:

* **Never replace without being asked.** An existing output is refused with
  :class:`OutputExistsError` unless the caller passes ``overwrite`` (``--force`` on the command
  lines, ``overwrite:=true`` on the nodes). Symlinks, device nodes, FIFOs and other non-regular
  files are never replaced, not even with ``overwrite``: the link itself would be swapped for a
  file (or the write would land where the link points).
* **Temporary files beside the target, created safely.** A file is written to a new temporary
  file in the target's folder (``.<name>.<random>.tmp<suffix>``, created with ``O_EXCL`` and
  ``O_NOFOLLOW`` by :func:`tempfile.mkstemp`), synced, then renamed over the target: a reader
  sees the old file or the new one, never half of one, and no fixed temporary name can be
  planted in advance.
* **One typed error, one line.** A full disk (``ENOSPC``, ``EDQUOT``), a file-size limit
  (``EFBIG``, e.g. ``prlimit --fsize``), a permission or read-only file system, a missing or
  non-directory parent: :class:`OutputError`, whose message names the path and the reason in
  one line. Tools print it as ``<tool>: error: <message>`` and exit non-zero.
"""

from __future__ import annotations

import errno
import os
import stat
import tempfile
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path

REASONS: dict[int, str] = {
    errno.ENOSPC: "no space left on the device",
    errno.EDQUOT: "disk quota exceeded",
    errno.EFBIG: "file size limit reached",
    errno.EACCES: "permission denied",
    errno.EPERM: "operation not permitted",
    errno.EROFS: "read-only file system",
    errno.ENOTDIR: "a parent is not a directory",
    errno.ENOENT: "a parent folder does not exist",
    errno.EISDIR: "is a directory",
    errno.ELOOP: "is a symbolic link",
}
"""One-line reasons by ``errno`` (anything else falls back to the system's message)."""


class OutputError(Exception):
    """An output cannot be written: the message is one line naming the path and the reason."""

    def __init__(self, path: str | Path, reason: str) -> None:
        super().__init__(f"{path}: {reason}")
        self.path = Path(path)
        self.reason = reason


class OutputExistsError(OutputError):
    """The output exists and the caller did not ask to replace it (or it may never be replaced)."""


def output_error(path: str | Path, exc: OSError) -> OutputError:
    """The :class:`OutputError` of an ``OSError`` raised while writing ``path``."""
    reason = REASONS.get(exc.errno or 0) or exc.strerror or str(exc) or type(exc).__name__
    where = exc.filename if exc.filename and str(exc.filename) != str(path) else None
    return OutputError(path, f"cannot write ({reason}{f': {where}' if where else ''})")


def check_replaceable(path: str | Path, overwrite: bool, *, directory: bool = False) -> None:
    """Refuse ``path`` when it exists and may not be replaced (see the module docstring).

    Args:
        path: The output (not followed if it is a symlink).
        overwrite: The caller asked to replace an existing output.
        directory: The output is a directory (a bag); else a regular file.

    Raises:
        OutputExistsError: ``path`` exists and ``overwrite`` is false, or it is a symlink or
            not of the expected kind.
    """
    path = Path(path)
    try:
        mode = os.lstat(path).st_mode
    except FileNotFoundError:
        return
    except OSError as exc:
        raise output_error(path, exc) from exc
    kind = "directory" if directory else "regular file"
    if stat.S_ISLNK(mode):
        raise OutputExistsError(path, "is a symbolic link; refusing to replace it")
    if (stat.S_ISDIR(mode) if directory else stat.S_ISREG(mode)) is False:
        raise OutputExistsError(path, f"exists and is not a {kind}; refusing to replace it")
    if not overwrite:
        raise OutputExistsError(path, "exists; pass --force (overwrite:=true) to replace it")


BAG_SUFFIXES = (".mcap", ".db3", ".yaml", ".zstd")
"""Files a rosbag2 bag directory may hold (anything else stops :func:`remove_bag`)."""


def remove_bag(path: str | Path) -> None:
    """Delete a rosbag2 bag directory that ``overwrite`` allowed to replace: only a directory
    with ``metadata.yaml`` holding nothing but bag files (no symlink, no folder) is removed.

    Raises:
        OutputError: ``path`` is not such a bag (nothing is removed) or cannot be removed.
    """
    path = Path(path)
    if path.is_symlink() or not path.is_dir() or not (path / "metadata.yaml").is_file():
        raise OutputExistsError(path, "exists and is not a rosbag2 bag; refusing to replace it")
    children = list(path.iterdir())
    for child in children:
        if child.is_symlink() or not child.is_file() or child.suffix not in BAG_SUFFIXES:
            raise OutputExistsError(
                path, f"holds {child.name}, not a bag file; refusing to replace it"
            )
    try:
        for child in children:
            child.unlink()
        path.rmdir()
    except OSError as exc:
        raise output_error(path, exc) from exc


def ensure_parent(path: str | Path) -> Path:
    """Create the folder of ``path`` (and its parents); :class:`OutputError` when it cannot."""
    parent = Path(path).parent
    try:
        parent.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise output_error(path, exc) from exc
    return parent


def check_writable(
    paths: list[Path], overwrite: bool, *, directories: tuple[Path, ...] = ()
) -> None:
    """Check, before any work, that every output may be created or replaced and its folder
    accepts a new file (a real temporary file is created and removed: ``os.access`` is not
    trusted, it says yes to root on a read-only mount).

    Raises:
        OutputError: the first output that cannot be written, with the reason.
    """
    for path in [*paths, *directories]:
        check_replaceable(path, overwrite, directory=path in directories)
        parent = ensure_parent(path)
        try:
            fd, probe = tempfile.mkstemp(prefix=f".{Path(path).name}.", suffix=".probe", dir=parent)
        except OSError as exc:
            raise output_error(path, exc) from exc
        os.close(fd)
        os.unlink(probe)


@contextmanager
def replacing(path: str | Path, overwrite: bool, sync: bool = True) -> Iterator[Path]:
    """Yield a new, empty temporary file beside ``path`` to write; on success it is synced
    and renamed over ``path`` (checked with :func:`check_replaceable` first), on any error it
    is removed. ``OSError`` raised while writing becomes :class:`OutputError`.

    Use it for libraries that take a file name (``savefig``, ``pyarrow``, ``ezc3d``): the
    temporary name keeps the target's suffix, so a format chosen by suffix is the same.
    ``sync=False`` skips the ``fsync`` (a file refreshed every second: still atomic for every
    reader, but a power cut may leave the previous version).
    """
    path = Path(path)
    check_replaceable(path, overwrite)
    parent = ensure_parent(path)
    try:
        fd, name = tempfile.mkstemp(
            prefix=f".{path.name}.", suffix=f".tmp{path.suffix}", dir=parent
        )
    except OSError as exc:
        raise output_error(path, exc) from exc
    os.close(fd)
    tmp = Path(name)
    try:
        yield tmp
        if sync:
            _sync(tmp)
        check_replaceable(path, overwrite)  # the target may have appeared meanwhile
        os.replace(tmp, path)
    except OSError as exc:
        tmp.unlink(missing_ok=True)
        raise output_error(path, exc) from exc
    except BaseException:
        tmp.unlink(missing_ok=True)
        raise


def write_bytes(path: str | Path, data: bytes, overwrite: bool = False, sync: bool = True) -> Path:
    """Write ``data`` to ``path`` atomically under the policy (see :func:`replacing`)."""
    with replacing(path, overwrite, sync) as tmp, open(tmp, "wb") as stream:
        stream.write(data)
    return Path(path)


def write_text(path: str | Path, text: str, overwrite: bool = False, sync: bool = True) -> Path:
    """Write UTF-8 ``text`` to ``path`` atomically under the policy (see :func:`replacing`)."""
    return write_bytes(path, text.encode("utf-8"), overwrite, sync)


def _sync(path: Path) -> None:
    """Flush a written file to the device, so the rename never publishes an empty file."""
    fd = os.open(path, os.O_RDONLY | os.O_NOFOLLOW)
    try:
        os.fsync(fd)
    finally:
        os.close(fd)
