"""The comparison bag: measured, predicted, residual and metric topics in one rosbag2 bag.

mcap storage, metadata version 9, written with :class:`origami_msgs_py.bag.ContractBagWriter`
(the contract's QoS recorded as each topic's offered profile), so that plain rosbags reads it
and ``vicon_replay`` replays it. Received messages are stored as the bytes that arrived.
``custom_data`` carries the :class:`~origami_msgs_py.provenance.Provenance`.

Log time (what replay schedules by) is the recorder's clock at receipt, as ``ros2 bag record``
does: bag time when the comparator follows ``/clock``. Before the first ``/clock`` the clock
reads zero; the message's header stamp is used then. Log times never decrease (a late message
is logged at the latest time already written), so the bag replays in receipt order.
"""

from __future__ import annotations

from pathlib import Path

from origami_msgs_py import contract
from origami_msgs_py.bag import ContractBagWriter
from origami_msgs_py.convert import Sample
from origami_msgs_py.provenance import Provenance


class ComparisonBag:
    """An open comparison bag; :meth:`close` finishes it (idempotent, call it on any exit).

    Args:
        path: Bag directory to create.
        subject: Vicon subject of the panel-pose topics.
        overwrite: Replace an existing bag at ``path`` (else refuse, naming it).
        provenance: Written to ``custom_data`` (default: this process's version and command
            line, source unknown).
    """

    def __init__(
        self,
        path: str | Path,
        subject: str = contract.SUBJECT,
        overwrite: bool = False,
        provenance: Provenance | None = None,
    ) -> None:
        self.path = Path(path)
        if self.path.exists():
            if not overwrite:
                raise FileExistsError(
                    f"{self.path}: comparison bag exists; choose another bag path or overwrite"
                )
            _remove_bag(self.path)
        self.path.parent.mkdir(parents=True, exist_ok=True)
        self.provenance = provenance or Provenance.of_process()
        self._writer = ContractBagWriter(self.path, subject, self.provenance.as_metadata())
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

    def write_raw(self, topic: str, msgtype: str, data: bytes, log_time_ns: int) -> None:
        """Store received CDR bytes as they are."""
        if not self.closed:
            self._writer.write_raw(topic, msgtype, log_time_ns, data)

    def write(self, sample: Sample, topic: str, log_time_ns: int) -> None:
        """Store a sample the comparator produced (residuals, pose errors, metrics)."""
        if not self.closed:
            self._writer.write(sample, topic=topic, log_time_ns=log_time_ns)

    def close(self) -> None:
        """Write the metadata and the mcap footer: the bag is valid from here on."""
        if not self.closed:
            self.closed = True
            self._writer.close()


def _remove_bag(path: Path) -> None:
    """Delete a previous rosbag2 bag directory (only bag files, refuse anything else)."""
    if not path.is_dir() or not (path / "metadata.yaml").exists():
        raise FileExistsError(f"{path}: exists and is not a rosbag2 bag; refusing to replace it")
    for child in path.iterdir():
        if child.is_dir() or child.suffix not in (".mcap", ".db3", ".yaml", ".zstd"):
            raise FileExistsError(
                f"{path}: holds {child.name}, not a bag file; refusing to replace"
            )
    for child in path.iterdir():
        child.unlink()
    path.rmdir()
