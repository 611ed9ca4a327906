"""``origami_resume``: resume a paused ``vicon_replay`` once the graph has matched (by hand).

The by-hand recipe starts the comparator and the simulator, then the replay with
``start_paused:=true``, then runs this: it waits until the named nodes and the replay have
reported on ``/origami/readiness`` that both sides of every stream between them have matched
(:mod:`origami_msgs_py.readiness`), says what it is still waiting for, and calls the replay's
``~/resume``. Exit 0 once resumed; 1 with a one-line reason on a timeout or a refusal.

    origami_resume --wait-for comparator origami_sim [--replay vicon_replay] [--timeout 600]
"""

from __future__ import annotations

import argparse
import sys
from collections.abc import Sequence

from origami_msgs_py.readiness import NotMatchedError, ReadinessMonitor

from origami_twin.graph import ServiceCallError, resume_when_matched


def main(argv: Sequence[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="origami_resume", description=__doc__.splitlines()[0])
    parser.add_argument(
        "--wait-for", nargs="*", default=["comparator", "origami_sim"], metavar="NODE",
        help="nodes that must have matched before the replay resumes (default: %(default)s)",
    )
    parser.add_argument("--replay", default="vicon_replay", help="the paused replay node's name")
    parser.add_argument(
        "--timeout", type=float, default=600.0,
        help="s to wait (a cold simulator compiles its kernels first; default: %(default)s)",
    )
    args = parser.parse_args(argv)

    import rclpy
    from rclpy.executors import SingleThreadedExecutor

    rclpy.init()
    node = rclpy.create_node("origami_resume")
    executor = SingleThreadedExecutor()
    executor.add_node(node)

    def note(missing: list[str]) -> None:
        print("waiting: " + "; ".join(missing), flush=True)

    try:
        resume_when_matched(
            ReadinessMonitor(node), node, lambda s: executor.spin_once(timeout_sec=s),
            args.wait_for, args.replay, args.timeout, note=note,
        )
    except (NotMatchedError, ServiceCallError) as exc:
        print(f"origami_resume: {exc}", file=sys.stderr)
        return 1
    except KeyboardInterrupt:
        return 130
    finally:
        executor.shutdown(timeout_sec=1.0)
        node.destroy_node()
        rclpy.try_shutdown()
    print(f"{args.replay} resumed: every stream of {', '.join(args.wait_for)} is matched")
    return 0


if __name__ == "__main__":
    sys.exit(main())
