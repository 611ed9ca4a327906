#!/usr/bin/env python3
"""Open an ``.rrd`` in Rerun's web viewer on 127.0.0.1 and screenshot it in headless Chromium.

Shows what a reviewer sees when opening the file with its default blueprint, without a display
or a GPU (Chromium renders WebGL in software, SwiftShader). How, for rerun-sdk 0.41:

* For each tab, a copy of the recording whose only blueprint is the default one on that tab
  (the viewer keeps a recording's own active blueprint over an ``.rbl`` loaded beside it) is
  served over HTTP on 127.0.0.1 by this process (with ``Access-Control-Allow-Origin``: the
  viewer page is on another port), and ``rerun --web-viewer --bind 127.0.0.1 URL`` hosts only
  the viewer's page and wasm. The page is opened as
  ``http://127.0.0.1:PORT/?url=<URL-encoded rrd URL>&renderer=webgl&persist=0``. (Passing the
  *file path* to ``rerun --web-viewer`` instead streams it through a gRPC proxy that, on a
  loaded machine, delivered it minutes later: the page showed the "Welcome" screen meanwhile.)
* Waiting is on events, each with a timeout that fails loudly: the file fetched from the file
  server; the blueprint active and every row ingested (the viewer's own state,
  ``WebHandle.viewer_state()``, the Viewer Control API's ``GetStateResponse``, names the
  blueprint's views and reports the ``bag_time`` range of the recording, compared with the
  file's last stamp); then, at the screenshot's size, the drawing settled (two
  identical consecutive screenshots). The page is small while the rows arrive (software WebGL
  redraws every view as they do: a small page loads several times faster). The blueprint's
  time panel is in ``Following`` mode, so the time cursor ends on the last sample: the 3D view
  shows the deployed structure and every plot is complete.

Chromium is driven over ``--remote-debugging-pipe`` (the DevTools protocol on file descriptors
3 and 4), so nothing beyond the standard library (and the venv's rerun/numpy) is needed.

Usage::

    .venv/bin/python tools/screenshot_rrd.py out/comparison.rrd --png out/comparison.png
    .venv/bin/python tools/screenshot_rrd.py out/comparison.rrd --tab Residuals --png res.png
    .venv/bin/python tools/screenshot_rrd.py out/comparison.rrd --all-tabs --png docs/review/

``--tab`` opens the file with the suite's default blueprint on that tab (the 3D eye framing
every panel pose of the file); ``--all-tabs`` writes one ``<stem>_<tab>.png`` per tab into the
``--png`` folder. Needs ``chromium`` (Debian: ``apt-get install -y chromium``) and the
``rerun`` CLI of the venv. Exit status 0 when every screenshot was written, 1 otherwise (one
line naming what did not happen in time and where the logs are).
"""

from __future__ import annotations

import argparse
import base64
import contextlib
import functools
import http.server
import json
import os
import shutil
import signal
import socket
import subprocess
import sys
import tempfile
import threading
import time
import urllib.parse
import urllib.request
from collections.abc import Callable, Iterator, Sequence
from pathlib import Path
from typing import Any, TypeVar

T = TypeVar("T")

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
POLL_S = 2.0
"""Interval between two looks at the page (s); settled = two identical screenshots this apart."""
LOADING_PX = (400, 300)
"""Viewport while the recording is ingested (px): software WebGL redraws every view as rows
arrive, and a small page makes that (and so the whole load) several times faster."""


def free_port() -> int:
    """A TCP port free on 127.0.0.1 right now."""
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return int(s.getsockname()[1])


def tab_file_name(tab: str) -> str:
    """``Constraint & energy`` -> ``Constraint_and_energy`` (screenshot and blueprint names)."""
    return tab.replace(" ", "_").replace("&", "and")


def wait_for(what: str, check: Callable[[], T | None], timeout_s: float, poll_s: float = POLL_S) -> T:
    """Poll ``check`` until it returns something other than None; ``TimeoutError`` naming
    ``what`` after ``timeout_s``."""
    deadline = time.monotonic() + timeout_s
    while True:
        value = check()
        if value is not None:
            return value
        if time.monotonic() > deadline:
            raise TimeoutError(f"{what}: not within {timeout_s:.0f} s")
        time.sleep(poll_s)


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


class FileServer:
    """A folder served over HTTP on 127.0.0.1 (any origin may fetch), remembering what was
    fetched so the caller can wait for the viewer to have asked for its files."""

    def __init__(self, folder: Path) -> None:
        served: set[str] = set()
        self._served = served

        class Handler(http.server.SimpleHTTPRequestHandler):
            def end_headers(self) -> None:
                self.send_header("Access-Control-Allow-Origin", "*")
                super().end_headers()

            def do_GET(self) -> None:
                name = urllib.parse.unquote(urllib.parse.urlsplit(self.path).path.lstrip("/"))
                super().do_GET()
                served.add(name)

            def log_message(self, format: str, *args: Any) -> None:
                pass  # the viewer's fetches are not news

        self._server = http.server.ThreadingHTTPServer(
            ("127.0.0.1", 0), functools.partial(Handler, directory=str(folder))
        )
        self._thread = threading.Thread(target=self._server.serve_forever, daemon=True)
        self._thread.start()

    def url(self, name: str) -> str:
        """The URL of ``name`` in the served folder."""
        return f"http://127.0.0.1:{self._server.server_address[1]}/{urllib.parse.quote(name)}"

    def fetched(self, name: str) -> bool:
        """Whether ``name`` was sent in full at least once."""
        return name in self._served

    def close(self) -> None:
        """Stop serving."""
        self._server.shutdown()
        self._server.server_close()
        self._thread.join(timeout=5)


class DevTools:
    """The DevTools protocol over Chromium's ``--remote-debugging-pipe`` (NUL-framed JSON)."""

    def __init__(self, chromium: str, width: int, height: int, log: Path) -> None:
        profile = log.parent / "chromium-profile"  # fresh: no state kept from another run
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
                f"--user-data-dir={profile}",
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


class ViewerPage:
    """One tab of Chromium showing the Rerun web viewer."""

    def __init__(self, browser: DevTools, url: str, width: int, height: int) -> None:
        self.browser = browser
        self.target = browser.call("Target.createTarget", {"url": "about:blank"})["targetId"]
        self.session = browser.call(
            "Target.attachToTarget", {"targetId": self.target, "flatten": True}
        )["sessionId"]
        self.resize(width, height)
        browser.call("Page.navigate", {"url": url}, self.session)

    def resize(self, width: int, height: int) -> None:
        """Set the viewport (px); the viewer lays itself out again."""
        self.browser.call(
            "Emulation.setDeviceMetricsOverride",
            {"width": width, "height": height, "deviceScaleFactor": 1, "mobile": False},
            self.session,
        )

    def close(self) -> None:
        """Close this tab."""
        self.browser.call("Target.closeTarget", {"targetId": self.target})

    def evaluate(self, expression: str) -> Any:
        """The value of a JavaScript expression in the page (None when undefined)."""
        reply = self.browser.call(
            "Runtime.evaluate", {"expression": expression, "returnByValue": True}, self.session
        )
        if "exceptionDetails" in reply:
            raise RuntimeError(f"page: {expression[:60]}...: {reply['exceptionDetails']}")
        return reply["result"].get("value")

    def screenshot(self) -> bytes:
        """The page as PNG bytes."""
        data = self.browser.call("Page.captureScreenshot", {"format": "png"}, self.session)
        return base64.b64decode(data["data"])

    def viewer_state(self) -> bytes | None:
        """The viewer's encoded ``GetStateResponse``, or None before the viewer has started."""
        encoded = self.evaluate(
            "window._handle && !window._handle.has_panicked() ? "
            "btoa(Array.from(window._handle.viewer_state(), c => String.fromCharCode(c))"
            ".join('')) : null"
        )
        if self.evaluate("window._handle ? window._handle.has_panicked() : false"):
            raise RuntimeError(f"the viewer crashed: {self.evaluate('window._handle.panic_message()')}")
        return None if encoded is None else base64.b64decode(encoded)


def _varint(data: bytes, i: int) -> tuple[int, int]:
    value = shift = 0
    while True:
        byte = data[i]
        value |= (byte & 0x7F) << shift
        i += 1
        if byte < 0x80:
            return value, i
        shift += 7


def protobuf_fields(data: bytes) -> list[tuple[int, int | bytes]] | None:
    """The ``(field number, value)`` pairs of a protobuf message (varints as int, length-
    delimited as bytes), or None when ``data`` is not a well-formed message."""
    out: list[tuple[int, int | bytes]] = []
    i = 0
    try:
        while i < len(data):
            key, i = _varint(data, i)
            number, wire = key >> 3, key & 7
            if number == 0:
                return None
            if wire == 0:
                value, i = _varint(data, i)
                out.append((number, value))
            elif wire == 2:
                length, i = _varint(data, i)
                if i + length > len(data):
                    return None
                out.append((number, data[i : i + length]))
                i += length
            elif wire in (1, 5):
                i += 8 if wire == 1 else 4
            else:
                return None
    except IndexError:
        return None
    return out


def timeline_ranges(state: bytes) -> dict[str, tuple[int, int]]:
    """Timeline name -> ``(min, max)`` (ns) in a viewer's ``GetStateResponse``.

    A timeline's entry is the message ``{1: {1: name}, 2: kind, 3: {1: min, 2: max}}``; it is
    looked for at any depth, so the surrounding layout of the response does not matter.
    """
    found: dict[str, tuple[int, int]] = {}

    def walk(message: bytes, depth: int) -> None:
        parts = protobuf_fields(message)
        if parts is None or depth > 6:
            return
        fields = dict(parts)
        name, bounds = fields.get(1), fields.get(3)
        if isinstance(name, bytes) and isinstance(bounds, bytes) and isinstance(fields.get(2), int):
            inner = dict(protobuf_fields(name) or [])
            limits = dict(protobuf_fields(bounds) or [])
            label = inner.get(1)
            if isinstance(label, bytes) and isinstance(limits.get(2), int):
                with contextlib.suppress(UnicodeDecodeError):
                    signed = [v - (1 << 64) if v >= 1 << 63 else v for v in
                              (int(limits.get(1, 0)), int(limits[2]))]
                    found[label.decode()] = (signed[0], signed[1])
                    return
        for _, value in parts:
            if isinstance(value, bytes) and len(value) > 2:
                walk(value, depth + 1)

    walk(state, 0)
    return found


def last_stamp_ns(rrd: Path) -> tuple[int, list[Any]]:
    """The last ``bag_time`` stamp (ns) of ``rrd`` and the panel translations (m) it holds."""
    import numpy as np
    from origami_sim.compare.rrd_read import read_rrd

    contents = read_rrd(rrd)
    last = max(int(np.max(times)) for parts in contents.temporal.values() for times, _ in parts)
    translations = [
        np.asarray(values, dtype=float).reshape(-1, 3)
        for (entity, component), parts in contents.temporal.items()
        if entity.startswith("/world/") and component == "Transform3D:translation"
        for _, values in parts
    ]
    return last, translations


def write_tab_recordings(rrd: Path, translations: list[Any], tabs: Sequence[str],
                         folder: Path) -> list[Path]:
    """One ``.rrd`` per tab: the recording of ``rrd`` (its chunks, properties included) with,
    as its only blueprint, the default one on that tab, the 3D eye framing ``translations``
    (m) and the time cursor following the data to its end.

    The file's own blueprint is left out: the viewer keeps a recording's active blueprint over
    an ``.rbl`` loaded beside it, so a tab cannot be chosen by adding one.
    """
    import numpy as np
    import rerun as rr
    import rerun.blueprint as rrb
    from origami_sim.compare.rerun_log import (
        APPLICATION_ID,
        RELEASE_TIMELINE,
        TABS,
        blueprint,
        framing_eye,
    )
    from rerun.chunk import RrdReader

    unknown = [tab for tab in tabs if tab not in TABS]
    if unknown:
        raise ValueError(f"unknown tab {unknown[0]!r}; the tabs are {', '.join(TABS)}")
    eye = None
    if translations:
        points = np.vstack(translations)
        eye = framing_eye(points.min(axis=0), points.max(axis=0))
    reader = RrdReader(rrd)
    store = next(entry for entry in reader.recordings() if entry.kind == "recording")
    paths = []
    for tab in tabs:
        layout = blueprint(eye=eye, active_tab=tab)
        layout.time_panel = rrb.TimePanel(
            state="collapsed", timeline=RELEASE_TIMELINE, play_state="following"
        )
        path = folder / f"{tab_file_name(tab)}.rrd"
        rec = rr.RecordingStream(APPLICATION_ID, recording_id=store.recording_id,
                                 send_properties=False)
        rec.set_sinks(rr.FileSink(str(path)), default_blueprint=layout)  # before the rows
        rec.send_chunks(reader.stream(store=store))
        rec.send_blueprint(layout, make_active=True, make_default=True)
        rec.flush()
        rec.disconnect()
        paths.append(path)
    return paths


def settled(page: ViewerPage, timeout_s: float, what: str) -> bytes:
    """The page's screenshot once two consecutive looks ``POLL_S`` apart are identical."""
    last: list[bytes] = []

    def check() -> bytes | None:
        image = page.screenshot()
        done = bool(last) and image == last[-1]
        last[:] = [image]
        return image if done else None

    return wait_for(f"{what}: the drawing did not settle", check, timeout_s)


@contextlib.contextmanager
def web_viewer(rerun: Path, urls: Sequence[str], log: Path) -> Iterator[Callable[[Sequence[str]], str]]:
    """``rerun --web-viewer`` on 127.0.0.1 hosting the viewer page (for ``urls``: it then
    starts no gRPC server); yields the function giving the page URL that opens some files."""
    port = free_port()
    env = dict(os.environ, BROWSER="true")  # the viewer must not try to open a browser itself
    with log.open("wb") as out:
        server = subprocess.Popen(
            [rerun, "--web-viewer", "--bind", "127.0.0.1", "--web-viewer-port", str(port),
             "--renderer", "webgl", *urls],
            stdout=out, stderr=subprocess.STDOUT, env=env, start_new_session=True,
        )
        try:
            def answers() -> bool | None:
                if server.poll() is not None:
                    raise RuntimeError(f"rerun --web-viewer exited with {server.returncode}")
                with contextlib.suppress(OSError), urllib.request.urlopen(
                    f"http://127.0.0.1:{port}/", timeout=2
                ):
                    return True
                return None

            wait_for(f"rerun --web-viewer on port {port}", answers, 60.0, poll_s=0.2)

            def page_url(files: Sequence[str]) -> str:
                query = urllib.parse.urlencode(
                    [("url", u) for u in files]
                    + [("renderer", "webgl"), ("persist", "0"), ("hide_welcome_screen", "")]
                )
                return f"http://127.0.0.1:{port}/?{query}"

            yield page_url
        finally:
            stop_group(server)


def screenshot_tabs(
    rrd: Path,
    pngs: dict[str, Path],
    *,
    width: int = 1200,
    height: int = 800,
    timeout_s: float = 600.0,
) -> dict[str, Path]:
    """Screenshot ``rrd`` on each tab of its default blueprint, ``{tab: png path}`` (each tab a
    page load: tens of seconds in software WebGL on a 2-core machine, minutes under load)."""
    from origami_sim.compare.rerun_log import blueprint

    if not rrd.is_file():
        raise FileNotFoundError(f"{rrd}: no such .rrd file")
    if not pngs:
        raise ValueError("no tab to screenshot")
    chromium = shutil.which("chromium") or shutil.which("chromium-browser")
    if chromium is None:
        raise FileNotFoundError("chromium not found (Debian: apt-get install -y chromium)")
    rerun = Path(sys.executable).parent / "rerun"
    if not rerun.exists():
        rerun = Path(shutil.which("rerun") or "rerun")
    logs = Path(tempfile.mkdtemp(prefix="screenshot_rrd_"))  # named in errors, else removed
    served = logs / "served"
    served.mkdir()
    last_ns, translations = last_stamp_ns(rrd)
    tabs = list(pngs)
    recordings = write_tab_recordings(rrd, translations, tabs, served)
    scene = str(blueprint().root_container.contents[0].name).encode()  # the 3D view's title
    files = FileServer(served)
    browser: DevTools | None = None
    try:
        with web_viewer(rerun, [files.url(recordings[0].name)], logs / "rerun.log") as page_url:
            browser = DevTools(chromium, width, height, logs / "chromium.log")
            for tab, recording in zip(tabs, recordings, strict=True):
                page = ViewerPage(browser, page_url([files.url(recording.name)]), *LOADING_PX)
                wait_for(f"tab {tab!r}: the viewer fetching {recording.name}",
                         lambda r=recording: files.fetched(r.name) or None, timeout_s)

                def ingested(page: ViewerPage = page) -> bool | None:
                    state = page.viewer_state()
                    if not state or scene not in state:  # not yet the file's blueprint
                        return None
                    span = timeline_ranges(state).get("bag_time")
                    return True if span is not None and span[1] >= last_ns else None

                wait_for(f"tab {tab!r}: the viewer ingesting {rrd} (bag_time up to {last_ns} "
                         "ns) with its blueprint", ingested, timeout_s)
                page.resize(width, height)
                image = settled(page, timeout_s, f"tab {tab!r}")
                page.close()
                pngs[tab].parent.mkdir(parents=True, exist_ok=True)
                pngs[tab].write_bytes(image)
        shutil.rmtree(logs, ignore_errors=True)
        return pngs
    except (OSError, RuntimeError, TimeoutError) as exc:
        raise RuntimeError(f"{exc} (logs of the viewer and of chromium in {logs})") from exc
    finally:
        if browser is not None:
            browser.close()
        files.close()


def screenshot(rrd: Path, png: Path, *, tab: str | None = None, **options: Any) -> Path:
    """One screenshot of ``rrd`` (on ``tab`` of the default blueprint, default its first)."""
    from origami_sim.compare.rerun_log import TABS

    return screenshot_tabs(rrd, {tab or TABS[0]: png}, **options)[tab or TABS[0]]


def main(argv: list[str] | None = None) -> int:
    """Command line: ``screenshot_rrd.py FILE.rrd [--png OUT] [--tab TAB | --all-tabs]``."""
    from origami_sim.compare.rerun_log import TABS

    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("rrd", type=Path, help="the .rrd file to show")
    parser.add_argument("--png", type=Path, help="screenshot path (default: next to the .rrd)")
    parser.add_argument("--width", type=int, default=1200, help="viewport width (px)")
    parser.add_argument("--height", type=int, default=800, help="viewport height (px)")
    parser.add_argument(
        "--timeout", type=float, default=600.0, help="longest wait for each step (s)"
    )
    parser.add_argument("--tab", choices=TABS, help="open this tab of the default blueprint")
    parser.add_argument(
        "--all-tabs", action="store_true", help="one screenshot per tab into the --png folder"
    )
    args = parser.parse_args(argv)
    if args.all_tabs:
        folder = args.png or args.rrd.parent
        jobs = {t: folder / f"{args.rrd.stem}_{tab_file_name(t)}.png" for t in TABS}
    else:
        jobs = {args.tab or TABS[0]: args.png or args.rrd.with_suffix(".png")}
    try:
        written = screenshot_tabs(
            args.rrd, jobs, width=args.width, height=args.height, timeout_s=args.timeout
        )
    except (OSError, RuntimeError, TimeoutError, ValueError) as exc:
        print(f"screenshot_rrd: error: {exc}", file=sys.stderr)
        return 1
    for png in written.values():
        print(f"screenshot: {png}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
