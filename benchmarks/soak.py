"""Soak: the whole suite, run after run, while busy processes load the machine.

The suite's multi-process tests (replay, comparator, simulator, demo, Dask workers) wait for
events, never for fixed times; under load a missed handshake shows up as a failure here, not as a
slow test. Each run is ``make test`` in the clone this script sits in (the venv is built once;
later runs only load the engine's cache), with ``--busy`` processes spinning on the CPU for the
whole run. There are no retries: the suite has no rerun plugin and a failed run counts as failed.

Each run appends one JSON line to ``--log`` (start time, commit, return code, wall seconds,
load average, the failed tests' names), so a soak can be read while it runs, and a later soak
of the same commit can be appended to the same file. While the file named by ``--pause-file``
exists, the soak waits between runs (to measure a benchmark on a quiet machine without
cutting a run short).

Run: ``.venv/bin/python benchmarks/soak.py [--runs 20] [--busy 2] [--log out/soak.jsonl]``.
Ends with ``soak: runs=<n> passed=<p> failed=<f> busy=<b> mean_wall_s=<s> commit=<sha>[,<sha>...]``
(each run records the commit it ran, read when it starts).
"""

from __future__ import annotations

import argparse
import json
import multiprocessing
import os
import re
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
FAILED_LINE = re.compile(r"^(FAILED|ERROR) (\S+)", re.MULTILINE)


def _spin() -> None:
    """Burn one core until terminated (the load the soak runs under)."""
    while True:
        pass


def _commit() -> str:
    out = subprocess.run(["git", "rev-parse", "--short", "HEAD"], cwd=ROOT,
                         capture_output=True, text=True, check=False)
    return out.stdout.strip() or "unknown"


def _one_run(index: int, log_dir: Path) -> dict:
    """``make test`` once; its output goes to ``log_dir/run-<index>.log``."""
    out_path = log_dir / f"run-{index:02d}.log"
    started = time.time()
    with out_path.open("w") as out:
        rc = subprocess.run(["make", "test"], cwd=ROOT, stdout=out, stderr=subprocess.STDOUT,
                            check=False).returncode
    text = out_path.read_text(errors="replace")
    summary = [line for line in text.splitlines() if re.match(r"^=+ .*(passed|failed)", line)]
    return {"run": index, "started": time.strftime("%Y-%m-%dT%H:%M:%S", time.gmtime(started)),
            "rc": rc, "wall_s": round(time.time() - started, 1),
            "loadavg_end": [round(x, 2) for x in os.getloadavg()],
            "summary": summary[-1] if summary else "no pytest summary (see the run's log)",
            "failed": [m.group(2) for m in FAILED_LINE.finditer(text)], "log": str(out_path)}


def main() -> int:
    """Run the suite ``--runs`` times under ``--busy`` spinning processes; print the headline."""
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--runs", type=int, default=20, help="suite runs")
    parser.add_argument("--busy", type=int, default=2, help="CPU-spinning processes beside it")
    parser.add_argument("--log", type=Path, default=ROOT / "out/soak.jsonl",
                        help="JSON lines, one per run (appended)")
    parser.add_argument("--pause-file", type=Path, default=ROOT / "out/soak.pause",
                        help="while this file exists, wait between runs")
    args = parser.parse_args()
    args.log.parent.mkdir(parents=True, exist_ok=True)
    log_dir = args.log.with_suffix("")
    log_dir.mkdir(exist_ok=True)
    results = []
    for index in range(1, args.runs + 1):
        while args.pause_file.exists():
            time.sleep(5.0)  # a person's pause between runs, not a wait for another process
        spinners = [multiprocessing.Process(target=_spin, daemon=True) for _ in range(args.busy)]
        for spinner in spinners:
            spinner.start()
        commit = _commit()  # per run: the clone may be updated between runs (git pull)
        try:
            result = _one_run(index, log_dir)
        finally:
            for spinner in spinners:
                spinner.terminate()
                spinner.join()
        result.update(commit=commit, busy=args.busy)
        results.append(result)
        with args.log.open("a") as log:
            log.write(json.dumps(result) + "\n")
        print(f"run {index}/{args.runs}: rc {result['rc']} in {result['wall_s']:.0f} s, "
              f"{result['summary']}", flush=True)
    passed = sum(r["rc"] == 0 for r in results)
    mean_wall = sum(r["wall_s"] for r in results) / max(len(results), 1)
    commits = ",".join(dict.fromkeys(r["commit"] for r in results))  # in order, each once
    print(f"soak: runs={len(results)} passed={passed} failed={len(results) - passed} "
          f"busy={args.busy} mean_wall_s={mean_wall:.0f} commit={commits}")
    return 0 if passed == len(results) else 1


if __name__ == "__main__":
    sys.exit(main())
