#!/usr/bin/env python3
"""Serve an ``.rrd`` in Rerun's web viewer on 127.0.0.1 and screenshot it in headless Chromium.

Shows what a reviewer sees when opening the file with its default blueprint, without a display
or a GPU: Chromium renders WebGL in software (SwiftShader), which needs about ten seconds to
draw. Chromium is driven over ``--remote-debugging-pipe`` (the DevTools protocol on file
descriptors 3 and 4), so nothing beyond the standard library is needed.

Usage::

    .venv/bin/python tools/screenshot_rrd.py out/comparison.rrd --png out/comparison.png
    .venv/bin/python tools/screenshot_rrd.py out/comparison.rrd --tab Residuals --png res.png
    .venv/bin/python tools/screenshot_rrd.py out/comparison.rrd --all-tabs --png docs/review/

``--tab`` opens the file with the suite's default blueprint on that tab (a ``.rbl`` blueprint
file loaded after the recording, with the 3D eye framing every panel pose of the file);
``--all-tabs`` writes one ``<stem>_<tab>.png`` per tab into the ``--png`` folder.

Needs ``chromium`` (Debian: ``apt-get install -y chromium``) and the ``rerun`` CLI of the venv.
Exit status 0 when the screenshot was written.
"""

from __future__ import annotations

import argparse
import base64
import contextlib
import json
import os
import shutil
import signal
import socket
import subprocess
import sys
import tempfile
import time
import urllib.parse
import urllib.request
from pathlib import Path
from typing import Any

CHROMIUM_FLAGS = (
    "--headless",
    "--no-sandbox",
    "--disable-gpu",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
    "--no-first-run",
    "--enable-unsafe-swiftshader",
)


def free_port() -> int:
    """A TCP port free on 127.0.0.1 right now."""
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return int(s.getsockname()[1])


def stop_group(process: subprocess.Popen[bytes]) -> None:
    """Stop a process started in its own session and everything it spawned (the venv's
    ``rerun`` is a launcher whose viewer server is a child process)."""
    for sig, wait_s in ((signal.SIGTERM, 10.0), (signal.SIGKILL, 10.0)):
        with contextlib.suppress(ProcessLookupError):
            os.killpg(process.pid, sig)
        try:
            process.wait(timeout=wait_s)
        except subprocess.TimeoutExpired:
            continue
        with contextlib.suppress(ProcessLookupError):
            os.killpg(process.pid, signal.SIGKILL)  # children left behind by the launcher
        return


def wait_http(url: str, timeout_s: float) -> None:
    """Wait until ``url`` answers, or raise ``TimeoutError``."""
    deadline = time.monotonic() + timeout_s
    while time.monotonic() < deadline:
        with contextlib.suppress(OSError), urllib.request.urlopen(url, timeout=2):
            return
        time.sleep(0.2)
    raise TimeoutError(f"{url} did not answer within {timeout_s:.0f} s")


class DevTools:
    """The DevTools protocol over Chromium's ``--remote-debugging-pipe`` (NUL-framed JSON)."""

    def __init__(self, chromium: str, width: int, height: int, log: Path) -> None:
        to_chrome_r, self._to_chrome = os.pipe()
        self._from_chrome, from_chrome_w = os.pipe()
        os.set_inheritable(to_chrome_r, True)
        os.set_inheritable(from_chrome_w, True)

        def map_fds() -> None:  # Chromium reads commands on fd 3 and answers on fd 4
            os.dup2(to_chrome_r, 3)
            os.dup2(from_chrome_w, 4)

        self._log = log.open("wb")
        self.process = subprocess.Popen(
            [
                chromium,
                *CHROMIUM_FLAGS,
                "--remote-debugging-pipe",
                f"--window-size={width},{height}",
            ],
            stdout=self._log,
            stderr=subprocess.STDOUT,
            preexec_fn=map_fds,  # only dup2 calls between fork and exec
            close_fds=False,
        )
        os.close(to_chrome_r)
        os.close(from_chrome_w)
        self._buffer = b""
        self._next_id = 0

    def call(
        self, method: str, params: dict[str, Any] | None = None, session: str | None = None
    ) -> Any:
        """Send one command and return its result (events in between are skipped)."""
        self._next_id += 1
        message: dict[str, Any] = {"id": self._next_id, "method": method, "params": params or {}}
        if session:
            message["sessionId"] = session
        os.write(self._to_chrome, json.dumps(message).encode() + b"\0")
        while True:
            reply = self._read()
            if reply.get("id") == self._next_id:
                if "error" in reply:
                    raise RuntimeError(f"chromium: {method} failed: {reply['error']}")
                return reply["result"]

    def _read(self) -> dict[str, Any]:
        while b"\0" not in self._buffer:
            chunk = os.read(self._from_chrome, 1 << 20)
            if not chunk:
                raise RuntimeError("chromium closed the DevTools pipe (see its log)")
            self._buffer += chunk
        raw, self._buffer = self._buffer.split(b"\0", 1)
        return json.loads(raw)

    def close(self) -> None:
        """Stop Chromium."""
        with contextlib.suppress(Exception):
            self.call("Browser.close")
        try:
            self.process.wait(timeout=10)
        except subprocess.TimeoutExpired:
            self.process.kill()
            self.process.wait()
        for fd in (self._to_chrome, self._from_chrome):
            with contextlib.suppress(OSError):
                os.close(fd)
        self._log.close()


def tab_blueprint(rrd: Path, tab: str, folder: Path) -> Path:
    """A ``.rbl`` of the default blueprint on ``tab``, framing the panel poses of ``rrd``."""
    import numpy as np
    from origami_sim.compare.rerun_log import APPLICATION_ID, TABS, blueprint, framing_eye
    from origami_sim.compare.rrd_read import read_rrd

    if tab not in TABS:
        raise ValueError(f"unknown tab {tab!r}; the tabs are {', '.join(TABS)}")
    contents = read_rrd(rrd)
    translations = [
        np.asarray(values, dtype=float).reshape(-1, 3)
        for (entity, component), parts in contents.temporal.items()
        if entity.startswith("/world/") and component == "Transform3D:translation"
        for _, values in parts
    ]
    eye = None
    if translations:
        points = np.vstack(translations)
        eye = framing_eye(points.min(axis=0), points.max(axis=0))
    path = folder / f"{tab.replace(' ', '_').replace('&', 'and')}.rbl"
    blueprint(eye=eye, active_tab=tab).save(APPLICATION_ID, path)
    return path


def screenshot(
    rrd: Path,
    png: Path,
    *,
    width: int = 1600,
    height: int = 1000,
    settle_s: float = 20.0,
    tab: str | None = None,
) -> Path:
    """Serve ``rrd`` with ``rerun --web-viewer`` on 127.0.0.1 and write a screenshot to ``png``
    (of ``tab`` of the default blueprint when given, see :func:`tab_blueprint`)."""
    if not rrd.is_file():
        raise FileNotFoundError(f"{rrd}: no such .rrd file")
    chromium = shutil.which("chromium") or shutil.which("chromium-browser")
    if chromium is None:
        raise FileNotFoundError("chromium not found (Debian: apt-get install -y chromium)")
    rerun = Path(sys.executable).parent / "rerun"
    if not rerun.exists():
        rerun = Path(shutil.which("rerun") or "rerun")
    web_port, grpc_port = free_port(), free_port()
    png.parent.mkdir(parents=True, exist_ok=True)
    env = dict(os.environ, BROWSER="true")  # the viewer must not try to open a browser itself
    logs = Path(tempfile.mkdtemp(prefix="screenshot_rrd_"))  # named in errors, else removed
    extra = [str(tab_blueprint(rrd, tab, logs))] if tab else []
    server_log = (logs / "rerun.log").open("wb")
    server = subprocess.Popen(
        [
            rerun,
            "--web-viewer",
            "--bind",
            "127.0.0.1",
            "--web-viewer-port",
            str(web_port),
            "--port",
            str(grpc_port),
            "--renderer",
            "webgl",
            str(rrd),
            *extra,
        ],
        stdout=server_log,
        stderr=subprocess.STDOUT,
        env=env,
        start_new_session=True,
    )
    browser: DevTools | None = None
    try:
        wait_http(f"http://127.0.0.1:{web_port}/", 30.0)
        proxy = urllib.parse.quote(f"rerun+http://127.0.0.1:{grpc_port}/proxy", safe="")
        url = f"http://127.0.0.1:{web_port}/?url={proxy}&renderer=webgl"
        browser = DevTools(chromium, width, height, logs / "chromium.log")
        target = browser.call("Target.createTarget", {"url": url})["targetId"]
        session = browser.call("Target.attachToTarget", {"targetId": target, "flatten": True})[
            "sessionId"
        ]
        browser.call(
            "Emulation.setDeviceMetricsOverride",
            {"width": width, "height": height, "deviceScaleFactor": 1, "mobile": False},
            session,
        )
        time.sleep(settle_s)  # software WebGL: load the wasm bundle, stream the file, draw
        data = browser.call("Page.captureScreenshot", {"format": "png"}, session)["data"]
        png.write_bytes(base64.b64decode(data))
        shutil.rmtree(logs, ignore_errors=True)
        return png
    except (OSError, RuntimeError, TimeoutError) as exc:
        raise RuntimeError(f"{exc} (logs of the viewer and of chromium in {logs})") from exc
    finally:
        if browser is not None:
            browser.close()
        stop_group(server)
        server_log.close()


def main(argv: list[str] | None = None) -> int:
    """Command line: ``screenshot_rrd.py FILE.rrd [--png OUT.png] [--settle S]``."""
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("rrd", type=Path, help="the .rrd file to show")
    parser.add_argument("--png", type=Path, help="screenshot path (default: next to the .rrd)")
    parser.add_argument("--width", type=int, default=1600, help="viewport width (px)")
    parser.add_argument("--height", type=int, default=1000, help="viewport height (px)")
    parser.add_argument("--settle", type=float, default=20.0, help="seconds to let it draw")
    parser.add_argument("--tab", help="open this tab of the default blueprint")
    parser.add_argument(
        "--all-tabs", action="store_true", help="one screenshot per tab into the --png folder"
    )
    args = parser.parse_args(argv)
    if args.all_tabs:
        from origami_sim.compare.rerun_log import TABS

        folder = args.png or args.rrd.parent
        jobs = [
            (t, folder / f"{args.rrd.stem}_{t.replace(' ', '_').replace('&', 'and')}.png")
            for t in TABS
        ]
    else:
        jobs = [(args.tab, args.png or args.rrd.with_suffix(".png"))]
    for tab, png in jobs:
        try:
            screenshot(
                args.rrd, png, width=args.width, height=args.height, settle_s=args.settle, tab=tab
            )
        except (OSError, RuntimeError, TimeoutError, ValueError) as exc:
            print(f"screenshot_rrd: error: {exc}", file=sys.stderr)
            return 1
        print(f"screenshot: {png}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
