"""The comparison's record: the comparison bag, and the three outputs kept together.

:class:`ComparisonBag` holds the measured, predicted, residual and metric topics in one rosbag2
bag; :class:`ComparisonRecord` keeps the bag, the ``.rrd`` and ``summary.json`` of a live
comparison durable together (flushed on a period, finished once, each closed even when another
fails).

mcap storage, metadata version 9, written with :class:`origami_msgs_py.bag.ContractBagWriter`
(the contract's QoS recorded as each topic's offered profile), so that plain rosbags reads it
and ``vicon_replay`` replays it. Received messages are stored as the bytes that arrived.
``custom_data`` carries the :class:`~origami_msgs_py.provenance.Provenance`.

Log time (what replay schedules by) is the recorder's clock at receipt, as ``ros2 bag record``
does: bag time when the comparator follows ``/clock``. Before the first ``/clock`` the clock
reads zero; the message's header stamp is used then. Log times never decrease (a late message
is logged at the latest time already written), so the bag replays in receipt order.

Durable: :meth:`ComparisonBag.flush` closes a chunk and refreshes ``metadata.yaml`` (else a
chunk closes at 1 MiB); the comparator calls it through :meth:`ComparisonRecord.flush` every
``flush_period_s`` of wall time, one clock for the three outputs, so a SIGKILL loses at most
that period, and
``vicon_bag_check --repair`` rebuilds the footer. A full disk stops the bag with one
:class:`~origami_msgs_py.output_files.OutputError`; the file keeps its complete chunks.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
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

from origami_sim.compare.rerun_log import RerunLog
from origami_sim.compare.session import ComparisonSession, Output
from origami_sim.compare.summary import (
    comparison_document,
    format_markdown,
    format_table,
    write_json,
)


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

    Raises:
        OutputError: the bag exists (and not ``overwrite``) or cannot be created.
    """

    def __init__(
        self,
        path: str | Path,
        subject: str = contract.SUBJECT,
        overwrite: bool = False,
        provenance: Provenance | None = None,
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


class ComparisonRecord:
    """The outputs of one live comparison: its bag, its ``.rrd`` and its ``summary.json``.

    :meth:`flush` (every ``flush_period_s``) makes what was received durable in all three, so a
    SIGKILL loses at most that period; :meth:`finish` (once, on any exit) decides what is
    pending, closes the bag and the ``.rrd`` and writes the final summary (``"complete": true``).

    Args:
        session: The comparison whose outputs these are (its log is ``log``).
        bag: The open comparison bag.
        log: The open Rerun log.
        summary_path: Where ``summary.json`` goes (checked by :func:`check_outputs`: ours).
        title: Heads the console table and the Rerun metrics text (the trial's name).
    """

    def __init__(
        self,
        session: ComparisonSession,
        bag: ComparisonBag,
        log: RerunLog,
        summary_path: Path,
        title: str,
    ) -> None:
        self.session = session
        self.bag = bag
        self.log = log
        self.summary_path = summary_path
        self.title = f"Comparison summary: {title}"
        self.undecodable: dict[str, int] = {}
        self.finished = False

    def write_raw(self, topic: str, msgtype: str, data: bytes, clock_ns: int,
                  header_ns: int | None) -> None:
        """Record received (or produced) bytes at the clock's time of receipt (ns)."""
        self.bag.write_raw(topic, msgtype, data, self.bag.log_time(clock_ns, header_ns))

    def flush(self) -> None:
        """A bag chunk, the ``.rrd`` and a refreshed summary (``OutputError``: a full disk)."""
        if not self.finished:
            self.bag.flush()
            self.log.flush()
            self._write_summary(self.session.values(), complete=False)

    def finish(
        self, emit: Callable[[list[Output]], None], failure: OutputError | None = None
    ) -> str:
        """Decide what is pending (its outputs go to ``emit`` unless the bag failed), close the
        bag and the ``.rrd`` and write the summary; returns the console table (idempotent).

        Each output is closed even when another fails; ``failure`` (what stopped the run) or
        else the first close that failed is raised after all were tried.
        """
        if self.finished:
            return ""
        self.finished = True
        outputs = self.session.finish()  # decides what is pending: the metrics count it
        if failure is None:  # a failed bag takes no more messages
            emit(outputs)
        metrics = self.session.values()
        errors = [failure] if failure else []
        for close in (
            lambda: self.log.metrics_document(format_markdown(metrics, self.title)),
            self.bag.close,
            self.log.close,
            lambda: self._write_summary(
                metrics, complete=not errors, error=str(errors[0]) if errors else ""
            ),
        ):
            try:
                close()
            except OutputError as exc:
                errors.append(exc)
            except Exception as exc:  # the Rerun bindings raise their own types
                errors.append(OutputError(self.log.rrd_path, f"cannot finish ({exc})"))
        if errors:
            raise errors[0]
        return format_table(metrics, self.title)

    def paths(self) -> str:
        """The three outputs, one per line (for the console)."""
        return (f"comparison bag: {self.bag.path}\nrerun file:     {self.log.rrd_path}\n"
                f"summary:        {self.summary_path}")

    def _write_summary(self, metrics: Mapping[str, float], complete: bool, error: str = "") -> None:
        files = {"rrd": self.log.rrd_path, "bag": self.bag.path, "summary": self.summary_path}
        document = comparison_document(
            metrics,
            {k: str(v) for k, v in files.items()},
            self.session.received,
            self.bag.counts,
            self.undecodable,
            complete=complete,
            error=error,
        )
        # ours since check_outputs; the periodic copies are not synced (see write_json)
        write_json(self.summary_path, document, overwrite=True, sync=complete,
                   provenance=self.bag.provenance)
