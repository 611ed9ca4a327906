"""Where a cold compile of the engine goes: CPU seconds per compiled unit, by numba's events.

Run: ``.venv/bin/python benchmarks/compile_profile.py [--top N]``

Compiles every kernel (:func:`origami_sim.dynamics.__main__.warm_up`) into an empty temporary
numba cache and prints, per dispatcher, the CPU seconds of its own compile (its ``numba:compile``
event minus the nested compiles of its callees) and how many type specialisations it got, then
the share spent holding numba's LLVM lock (optimisation and machine code). numba links every
callee's module into its caller and optimises the lot again (``CPUCodeLibrary.finalize``), so a
unit's own seconds grow with its call tree: the loops and the ensemble at the top pay for
everything below them. ``benchmarks/sim_speed.py`` runs this script for its
``cold_compile_cpu_s`` figure.
"""

from __future__ import annotations

import argparse
import collections
import os
import tempfile
import time
from typing import Any


def main() -> int:
    """Profile one cold compile; ends with the headline line."""
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--top", type=int, default=12, help="units listed, most expensive first")
    args = ap.parse_args()
    with tempfile.TemporaryDirectory(prefix="origami_cold_") as tmp:
        os.environ["NUMBA_CACHE_DIR"] = tmp  # read by origami_sim.numba_cache at first compile
        own, count, llvm_s, total = _profile()
    print(f"cold compile into an empty cache: {total:.1f} s cpu, {llvm_s:.1f} s of it holding "
          f"numba's LLVM lock; {len(own)} compiled units, {sum(count.values())} specialisations")
    print("  own cpu s  specialisations  unit")
    for name, seconds in own.most_common(args.top):
        print(f"  {seconds:9.2f}  {count[name]:15d}  {name}")
    print(f"compile_profile: cpu_s={total:.1f} llvm_s={llvm_s:.1f} units={len(own)} "
          f"specialisations={sum(count.values())}")
    return 0


def _profile() -> tuple[collections.Counter[str], collections.Counter[str], float, float]:
    """(own CPU s per unit, specialisations per unit, s under the LLVM lock, total CPU s)."""
    from numba.core import event

    own: collections.Counter[str] = collections.Counter()
    count: collections.Counter[str] = collections.Counter()
    stack: list[list[Any]] = []  # [unit, cpu at start, cpu of nested compiles]
    llvm = [0.0, 0.0, 0]  # total, start of the outermost hold, depth of holds

    class Compiles(event.Listener):
        def on_start(self, ev: event.Event) -> None:
            stack.append([ev.data["dispatcher"].py_func.__qualname__, time.process_time(), 0.0])

        def on_end(self, ev: event.Event) -> None:
            name, t0, nested = stack.pop()
            spent = time.process_time() - t0
            own[name] += spent - nested
            count[name] += 1
            if stack:
                stack[-1][2] += spent

    class LlvmLock(event.Listener):
        def on_start(self, ev: event.Event) -> None:
            if llvm[2] == 0:
                llvm[1] = time.process_time()
            llvm[2] += 1

        def on_end(self, ev: event.Event) -> None:
            llvm[2] -= 1
            if llvm[2] == 0:
                llvm[0] += time.process_time() - llvm[1]

    event.register("numba:compile", Compiles())
    event.register("numba:llvm_lock", LlvmLock())
    t0 = time.process_time()
    from origami_sim.dynamics.__main__ import warm_up

    warm_up()
    return own, count, llvm[0], time.process_time() - t0


if __name__ == "__main__":
    raise SystemExit(main())
