"""The comparison bag: measured, predicted, residual and metric topics in one rosbag2 bag.

mcap storage, metadata version 9, written with :class:`origami_msgs_py.bag.ContractBagWriter`
(the contract's QoS recorded as each topic's offered profile), so that plain rosbags reads it
and ``vicon_replay`` replays it. Received messages are stored as the bytes that arrived.
``custom_data`` carries the :class:`~origami_msgs_py.provenance.Provenance`.

Log time (what replay schedules by) is the recorder's clock at receipt, as ``ros2 bag record``
does: bag time when the comparator follows ``/clock``. Before the first ``/clock`` the clock
reads zero; the message's header stamp is used then. Log times never decrease (a late message
is logged at the latest time already written), so the bag replays in receipt order.

Durable: a chunk is closed and ``metadata.yaml`` refreshed every ``flush_period_s`` (s wall) and
on :meth:`ComparisonBag.flush`, so a SIGKILL loses at most that period, and
``vicon_bag_check --repair`` rebuilds the footer. A full disk stops the bag with one
:class:`~origami_msgs_py.output_files.OutputError`; the file keeps its complete chunks.
"""

from __future__ import annotations

from pathlib import Path

from origami_msgs_py import contract
from origami_msgs_py.bag import ContractBagWriter
from origami_msgs_py.convert import Sample
from origami_msgs_py.output_files import (
    OutputError,
    check_replaceable,
    check_writable,
    remove_bag,
)
from origami_msgs_py.provenance import Provenance

FLUSH_PERIOD_S = 0.5
"""Wall time between chunk closes (s): a SIGKILL loses at most this much of the recording."""


def check_outputs(bag: Path, files: list[Path], overwrite: bool) -> None:
    """Refuse to start unless every output of a comparison may be written: the bag directory and
    ``files`` (the ``.rrd``, the summary) are new or ``overwrite`` is set, and their folders take
    new files. Checked before anything is created or removed.

    Raises:
        OutputError: the first output that cannot be written (one line, with the reason).
    """
    check_writable(files, overwrite, directories=(bag,))
    for path in files:  # a replaced output never mixes with its predecessor
        if overwrite and path.exists():
            try:
                path.unlink()
            except OSError as exc:
                raise OutputError(
                    path, f"cannot remove the previous output ({exc.strerror})"
                ) from exc


class ComparisonBag:
    """An open comparison bag; :meth:`close` finishes it (idempotent, call it on any exit).

    Args:
        path: Bag directory to create.
        subject: Vicon subject of the panel-pose topics.
        overwrite: Replace an existing bag at ``path`` (else refuse, naming it).
        provenance: Written to ``custom_data`` (default: this process's version and command
            line, source unknown).
        flush_period_s: Close a chunk at least this often (s wall; see the module docstring).

    Raises:
        OutputError: the bag exists (and not ``overwrite``) or cannot be created.
    """

    def __init__(
        self,
        path: str | Path,
        subject: str = contract.SUBJECT,
        overwrite: bool = False,
        provenance: Provenance | None = None,
        flush_period_s: float = FLUSH_PERIOD_S,
    ) -> None:
        self.path = Path(path)
        check_replaceable(self.path, overwrite, directory=True)
        if self.path.exists():
            remove_bag(self.path)
        try:
            self.path.parent.mkdir(parents=True, exist_ok=True)
        except OSError as exc:
            raise OutputError(self.path, f"cannot create its folder ({exc.strerror})") from exc
        self.provenance = provenance or Provenance.of_process()
        self._writer = ContractBagWriter(
            self.path, subject, self.provenance.as_metadata(), flush_period_s=flush_period_s
        )
        self._writer.__enter__()
        self._last_log_ns = 0
        self.closed = False

    @property
    def counts(self) -> dict[str, int]:
        """Messages written per topic."""
        return dict(self._writer.counts)

    def log_time(self, clock_ns: int, header_ns: int | None) -> int:
        """The log time of a message received at ``clock_ns`` with ``header_ns`` (see module)."""
        stamp = clock_ns if clock_ns > 0 else (header_ns or 0)
        self._last_log_ns = max(self._last_log_ns, int(stamp))
        return self._last_log_ns

    @property
    def failure(self) -> OutputError | None:
        """The write error that stopped the bag, if any."""
        return self._writer.failure

    def flush(self) -> None:
        """Write what is pending whole (``OutputError`` on a full disk; see the module)."""
        if not self.closed:
            self._writer.flush()

    def write_raw(self, topic: str, msgtype: str, data: bytes, log_time_ns: int) -> None:
        """Store received CDR bytes as they are (``OutputError`` once the bag has failed)."""
        if not self.closed:
            self._writer.write_raw(topic, msgtype, log_time_ns, data)

    def write(self, sample: Sample, topic: str, log_time_ns: int) -> None:
        """Store a sample the comparator produced (residuals, pose errors, metrics)."""
        if not self.closed:
            self._writer.write(sample, topic=topic, log_time_ns=log_time_ns)

    def close(self) -> None:
        """Write the metadata and the mcap footer: the bag is valid from here on
        (``OutputError`` when the end cannot be written: the complete chunks stay)."""
        if not self.closed:
            self.closed = True
            self._writer.close()
