"""Fuzz the reader surface: seeded mutations, each case through the tool's own ``main`` in a
forked child (so a crash, a memory blow-up or a hang is counted, not fatal).

Targets and outcomes: ``tests/helpers/fuzz_targets.py``. Each child runs under an address-space
limit (``--memory-gib`` above what the parent maps) and a time limit (``--timeout``); a child
killed by a signal is a ``crash``, one past the time limit a ``hang``, a ``MemoryError`` a
``traceback``.

Usage: ``.venv/bin/python benchmarks/fuzz.py [--cases 1000] [--seed 16] [--targets NAME ...]``.
Prints the outcome counts per target and the headline
``fuzz: cases=... tracebacks=... crashes=... empty_reasons=... silent=...``.
"""

from __future__ import annotations

import argparse
import contextlib
import json
import os
import resource
import select
import signal
import sys
import tempfile
import time
from collections import Counter
from pathlib import Path
from random import Random

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests"))

from helpers.fuzz_targets import (
    OUTCOMES,
    TARGETS,
    Target,
    run_case,
    unmutated_case,
)


def _in_child(target: Target, seed: Path, case_seed: int, workdir: Path, timeout_s: float,
              memory_bytes: int) -> tuple[str, str]:
    """One case in a forked child: (outcome, detail)."""
    read_end, write_end = os.pipe()
    pid = os.fork()
    if pid == 0:  # child
        os.setpgid(0, 0)  # its own group: what it starts (the C3D parser) is killed with it
        os.close(read_end)
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, 1)
        os.dup2(devnull, 2)
        with open("/proc/self/statm") as statm:
            mapped = int(statm.read().split()[0]) * os.sysconf("SC_PAGE_SIZE")
        resource.setrlimit(resource.RLIMIT_AS, (mapped + memory_bytes, mapped + memory_bytes))
        signal.alarm(max(1, int(timeout_s)))
        try:
            rng = Random(case_seed)
            case = target.make_case(seed, rng, workdir)
            result = run_case(target, case)
        except BaseException as exc:  # the harness itself must report, not die
            result = ("traceback", f"harness: {type(exc).__name__}: {exc}")
        os.write(write_end, json.dumps(result).encode())
        os._exit(0)
    os.close(write_end)
    with contextlib.suppress(PermissionError, ProcessLookupError):  # the child may be first
        os.setpgid(pid, pid)
    chunks = []
    while True:  # until the child exits: a grandchild may hold the pipe open after that
        if select.select([read_end], [], [], 0.2)[0]:
            if not (chunk := os.read(read_end, 65536)):
                _, status = os.waitpid(pid, 0)  # end of file: the child is done writing
                break
            chunks.append(chunk)
        done, status = os.waitpid(pid, os.WNOHANG)
        if done:
            break
    with contextlib.suppress(ProcessLookupError):
        os.killpg(pid, signal.SIGKILL)  # anything the case left running
    while select.select([read_end], [], [], 0)[0] and (chunk := os.read(read_end, 65536)):
        chunks.append(chunk)
    os.close(read_end)
    if os.WIFSIGNALED(status):
        sig = os.WTERMSIG(status)
        return ("hang", "time limit") if sig == signal.SIGALRM else ("crash", signal.Signals(sig).name)
    if not chunks:
        return "crash", f"child exit status {os.WEXITSTATUS(status)} without a result"
    outcome, detail = json.loads(b"".join(chunks))
    return outcome, detail


def _warm_up(target: Target, seeds: list[Path], workdir: Path) -> None:
    """The unmutated seeds once in this process (imports, numba compilation before forking)."""
    for i, seed in enumerate(seeds):
        run_case(target, unmutated_case(seed, workdir / f"warm{i}"))


def main(argv: list[str] | None = None) -> int:
    """Run the fuzz campaign; returns 1 if any case was a traceback, crash, hang, empty
    reason or silent wrong result."""
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--cases", type=int, default=1000, help="cases per target")
    parser.add_argument("--seed", type=int, default=16, help="campaign seed")
    parser.add_argument("--targets", nargs="*", default=list(TARGETS), choices=list(TARGETS))
    parser.add_argument("--timeout", type=float, default=120.0, help="per case (s)")
    parser.add_argument("--memory-gib", type=float, default=6.0, help="child address space (GiB)")
    parser.add_argument("--show", type=int, default=3, help="findings printed per outcome")
    args = parser.parse_args(argv)
    totals: Counter[str] = Counter()
    started = time.monotonic()
    with tempfile.TemporaryDirectory(prefix="origami_fuzz_") as tmp:
        root = Path(tmp)
        for name in args.targets:
            target = TARGETS[name]
            work = root / name.replace(":", "_")
            work.mkdir()
            seeds = target.seeds(work)
            if not seeds:
                print(f"{name:28s} skipped: no seed files (third-party data absent)")
                continue
            _warm_up(target, seeds, work)
            counts: Counter[str] = Counter()
            shown: Counter[str] = Counter()
            t0 = time.monotonic()
            for i in range(args.cases):
                case_seed = args.seed * 1_000_003 + i
                seed = seeds[Random(case_seed).randrange(len(seeds))]
                outcome, detail = _in_child(target, seed, case_seed, work / f"c{i}", args.timeout,
                                            int(args.memory_gib * 2**30))
                counts[outcome] += 1
                if outcome not in ("ok", "refused") and shown[outcome] < args.show:
                    shown[outcome] += 1
                    print(f"  {name} case {case_seed}: {outcome}: {detail[:200]}")
            totals.update(counts)
            listed = " ".join(f"{o}={counts[o]}" for o in OUTCOMES if counts[o])
            print(f"{name:28s} cases={sum(counts.values())} {listed} "
                  f"({(time.monotonic() - t0) / max(1, args.cases) * 1e3:.0f} ms/case)", flush=True)
    load = os.getloadavg()[0]
    print(f"elapsed {time.monotonic() - started:.0f} s, load average {load:.1f}")
    print(
        f"fuzz: cases={sum(totals.values())} tracebacks={totals['traceback']} "
        f"crashes={totals['crash'] + totals['hang']} empty_reasons={totals['empty_reason']} "
        f"silent={totals['silent']}"
    )
    bad = sum(totals[o] for o in ("traceback", "crash", "hang", "empty_reason", "silent"))
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
