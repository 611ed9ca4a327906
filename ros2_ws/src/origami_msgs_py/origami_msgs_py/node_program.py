"""The program around a node: ``--help``, signals, ``rclpy.init``, start-up errors, a prompt exit.

Every node of the suite runs the same way, so the node files say only what differs (how the
node is made, how it runs, what it closes):

1. ``--help`` / ``-h`` prints the node's parameter table and exits 0 before rclpy is touched;
2. SIGINT / SIGTERM are taken over (:mod:`origami_msgs_py.stop_signals`: during start-up they
   exit at once, afterwards they call the node's stop path);
3. ``rclpy.init`` without rclpy's own signal handlers; malformed ``--ros-args`` are one line
   and exit 2;
4. the body makes and runs the node; a :class:`~origami_msgs_py.parameters.ParameterError` is
   one line and exit 2, a refusal the node names (a bag, an output, a model file) one line and
   exit 1;
5. rclpy is shut down, and when this process runs the node (not a test importing it) it exits
   at once after flushing stdout and stderr: the body has closed every output by then, and the
   interpreter's teardown of numba, Rerun and DDS (about 0.8 s on a 2-core machine) holds
   nothing the user needs, while a stop must end within 2 s of the signal.
"""

from __future__ import annotations

import contextlib
import os
import sys
from collections.abc import Callable
from dataclasses import dataclass

from origami_msgs_py import parameters
from origami_msgs_py.stop_signals import StopSignals

EXIT_OK, EXIT_REFUSED, EXIT_PARAMETER = 0, 1, 2


@dataclass(frozen=True)
class NodeProgram:
    """How one node's executable starts and ends (see the module docstring).

    Attributes:
        name: The node's (and its executable's) name, which prefixes every error line.
        summary: One sentence for ``--help``.
        table: The node's parameter table.
        refusals: Errors of the body reported as one line and ``refusal_code`` (besides
            ``ParameterError``, which is always exit 2).
        refusal_code: The exit status of a refusal.
        second: What a second signal does (``"exit"`` or ``"ignore"``, see StopSignals).
    """

    name: str
    summary: str
    table: parameters.ParameterTable
    refusals: tuple[type[Exception], ...] = ()
    refusal_code: int = EXIT_REFUSED
    second: str = "exit"

    def main(
        self,
        args: list[str] | None,
        early: StopSignals | None,
        body: Callable[[StopSignals], int],
    ) -> int:
        """Run ``body(signals)`` between the start and the end above; returns its exit code
        (and exits the process with it at once when ``early`` says this process runs the
        node: :func:`~origami_msgs_py.stop_signals.install_for` returned signals)."""
        argv = sys.argv[1:] if args is None else args
        if parameters.wants_help(argv):
            print(parameters.help_text(self.name, self.summary, self.table), end="")
            return EXIT_OK
        code = self._run(args, early or StopSignals(self.name, second=self.second).install(),
                         body)
        if early is not None:
            exit_now(code)
        return code

    def _run(self, args: list[str] | None, signals: StopSignals,
             body: Callable[[StopSignals], int]) -> int:
        import rclpy
        from rclpy.signals import SignalHandlerOptions

        try:
            rclpy.init(args=args, signal_handler_options=SignalHandlerOptions.NO)
        except Exception as exc:  # rcl's parse errors of --ros-args come as a private RCLError
            return self.error(exc, EXIT_PARAMETER)
        try:
            return body(signals)
        except parameters.ParameterError as exc:
            return self.error(exc, EXIT_PARAMETER)
        except self.refusals as exc:
            return self.error(exc, self.refusal_code)
        finally:
            rclpy.try_shutdown()

    def error(self, exc: BaseException | str, code: int = EXIT_REFUSED) -> int:
        """Print ``<node>: error: <reason>`` on stderr; returns ``code``."""
        print(f"{self.name}: error: {exc}", file=sys.stderr, flush=True)
        return code


def exit_now(code: int) -> None:
    """Flush stdout and stderr, then end the process with ``code`` without the interpreter's
    teardown (see the module docstring: call it only once every output is closed)."""
    for stream in (sys.stdout, sys.stderr):
        with contextlib.suppress(OSError, ValueError):  # a closed pipe: nothing more to say
            stream.flush()
    os._exit(code)
