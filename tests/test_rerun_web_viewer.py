"""The .rrd opens in Rerun's web viewer with its default blueprint, and every view of every tab
draws its data: served on 127.0.0.1 (tools/screenshot_rrd.py: the viewer hosted by
``rerun --web-viewer``, the file and the tab's blueprint over HTTP), each tab screenshotted in
headless Chromium (software WebGL) once the viewer has ingested every row and the drawing has
settled. Each view's cell of the screenshot must hold a palette colour of the series it plots,
across the view (wider than its legend swatches: a drawn line), and each of the tab's palette
colours must be drawn in some view (a prediction equal to the measurement hides it in one);
the closure-error views (automatic axis colours) coloured lines; the text tabs rendered text.
The recording is the SYNTHETIC trial of tests/test_compare_session.py. Screenshots are kept in
$ORIGAMI_SCREENSHOT_DIR when set (docs/review/ holds the ones the README shows).

Opt-in (``ORIGAMI_WEB_VIEWER_TEST=1``), not part of ``make test`` even where Chromium is
installed: each tab is a page load that takes 30-60 s on a quiet 2-core machine and several
minutes under load (software WebGL), so the seven tabs exceed the suite's 60 s budget for one
test and their duration depends on the machine's load.
"""

from __future__ import annotations

import importlib.util
import math
import os
import shutil
from pathlib import Path

import numpy as np
import pytest
import rerun.blueprint as rrb
from matplotlib.image import imread
from origami_msgs_py import palette
from origami_sim.compare.geometry import scene_geometry
from origami_sim.compare.rerun_log import TABS, RerunLog, blueprint
from origami_sim.compare.session import ComparisonSession
from origami_sim.compare.summary import format_markdown
from test_compare_session import synthetic_trial

REPO = Path(__file__).resolve().parents[1]
WIDTH, HEIGHT = 1200, 800
SCENE_SHARE = 2 / 5
"""The 3D view's share of the width (the blueprint's ``column_shares=[2, 3]``)."""
TOP_PX, BOTTOM_PX = 64, 32
"""The viewer's top bar and tab bar above the tab's views, the collapsed time panel below."""
TITLE_PX, INSET_PX = 30, 4
"""A view's title bar (and a margin), the margin kept off a cell's other sides (px)."""
LINE_SPAN_PX = 25
"""Width (px) a colour must span in a view to be a drawn series: a legend swatch or an
instant's marker spans about 10."""

pytestmark = pytest.mark.slow


def _tool():
    spec = importlib.util.spec_from_file_location(
        "screenshot_rrd", REPO / "tools" / "screenshot_rrd.py"
    )
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def mask_of(image: np.ndarray, rgb: tuple[int, int, int], tolerance: float = 30.0) -> np.ndarray:
    """Pixels of ``image`` (floats 0..1) drawn in ``rgb`` (0..255) over the white background,
    at least 35 % opaque: a thin line is anti-aliased into lighter shades of its colour, while
    grey (text, grid) is off that colour's direction from white."""
    ink = 255.0 - image[..., :3] * 255.0
    direction = 255.0 - np.asarray(rgb, dtype=float)
    alpha = ink @ direction / (direction @ direction)
    off = np.linalg.norm(ink - alpha[..., None] * direction, axis=-1)
    return (alpha > 0.35) & (off < tolerance)


def saturated(image: np.ndarray) -> np.ndarray:
    """Pixels of a line in any colour (text, grid and background are grey)."""
    rgb = image[..., :3]
    return (rgb.max(axis=-1) - rgb.min(axis=-1)) > 0.25


def span_px(mask: np.ndarray) -> int:
    """How many pixel columns hold the colour: a plotted line runs across the view, while the
    legend's swatches are stacked in one narrow column and an instant's marker is a dot."""
    return int(mask.any(axis=0).sum())


def view_cells(tab: str) -> list[tuple[rrb.View, np.s_]]:
    """Each view of ``tab`` with its cell of the screenshot, below the view's title bar.

    The layout is the one the viewer gives the blueprint: the tab's views right of the 3D view,
    a ``Grid`` in equal cells (``grid_columns``, else ceil(sqrt(n)) columns, filled row by row),
    a ``Vertical`` in equal rows.
    """
    tabs = blueprint().root_container.contents[1]
    container = tabs.contents[TABS.index(tab)]
    views = [container] if isinstance(container, rrb.View) else list(container.contents)
    if isinstance(container, rrb.Vertical):
        columns = 1
    else:
        columns = getattr(container, "grid_columns", None) or math.ceil(math.sqrt(len(views)))
    rows = math.ceil(len(views) / columns)
    left, top = WIDTH * SCENE_SHARE, TOP_PX
    width, height = (WIDTH - left) / columns, (HEIGHT - TOP_PX - BOTTOM_PX) / rows
    cells = []
    for k, view in enumerate(views):
        x0, y0 = left + (k % columns) * width, top + (k // columns) * height
        cells.append((view, np.s_[round(y0 + TITLE_PX) : round(y0 + height - INSET_PX),
                                  round(x0 + INSET_PX) : round(x0 + width - INSET_PX)]))
    return cells


def expected_colours(view: rrb.View) -> tuple[tuple[int, int, int], ...]:
    """The palette colours a view's series are drawn in (empty: automatic colours, or text)."""
    origin = str(view.origin)
    if origin.startswith(("/hinge_states", "/root")):
        return (palette.MEASURED, palette.A_PRIORI)
    if origin.startswith(("/residuals", "/pose_errors")):
        return (palette.RESIDUAL,)
    if origin.startswith("/energy"):
        return (palette.A_PRIORI,)
    return ()


def check_tab(tab: str, image: np.ndarray) -> None:
    """Every view of ``tab`` in ``image`` draws its data (see the module docstring): a view's
    series in one of its palette colours at least (where the prediction equals the measurement
    its line covers the other), and each of the tab's palette colours drawn in some view."""
    assert image.shape[:2] == (HEIGHT, WIDTH)
    unseen = {rgb for view, _ in view_cells(tab) for rgb in expected_colours(view)}
    for view, cell in view_cells(tab):
        name = f"{tab}: view {view.name!r}"
        if isinstance(view, rrb.TextDocumentView | rrb.TextLogView):
            dark = int((image[cell][..., :3].mean(axis=-1) < 0.4).sum())
            assert dark > 500, f"{name}: no text rendered ({dark} dark pixels)"
        elif colours := expected_colours(view):
            spans = {rgb: span_px(mask_of(image[cell], rgb)) for rgb in colours}
            drawn = {rgb for rgb, span in spans.items() if span > LINE_SPAN_PX}
            assert drawn, f"{name}: no series drawn in {colours} (px wide: {spans})"
            unseen -= drawn
        else:
            span = span_px(saturated(image[cell]))
            assert span > LINE_SPAN_PX, f"{name}: no coloured series drawn ({span} px wide)"
    assert not unseen, f"{tab}: no view draws a series in {sorted(unseen)}"


@pytest.mark.skipif(
    os.environ.get("ORIGAMI_WEB_VIEWER_TEST") != "1",
    reason="web-viewer screenshots are opt-in (minutes of software WebGL): set "
    "ORIGAMI_WEB_VIEWER_TEST=1",
)
@pytest.mark.skipif(
    shutil.which("chromium") is None, reason="chromium not installed (apt-get install -y chromium)"
)
@pytest.mark.timeout(3600)
def test_web_viewer_draws_every_view_of_every_tab(tmp_path: Path) -> None:
    rrd = tmp_path / "synthetic.rrd"
    log = RerunLog(rrd, geometry=scene_geometry(None), recording_name="synthetic_trial")
    session = ComparisonSession(log=log)
    for topic, sample in synthetic_trial():
        session.on_sample(topic, sample)
    session.finish()
    log.metrics_document(format_markdown(session.values()))  # as the comparator and trial do
    log.close()
    keep = os.environ.get("ORIGAMI_SCREENSHOT_DIR")
    folder = Path(keep) if keep else tmp_path
    tool = _tool()
    pngs = {tab: folder / f"synthetic_{tool.tab_file_name(tab)}.png" for tab in TABS}
    tool.screenshot_tabs(rrd, pngs, width=WIDTH, height=HEIGHT)
    for tab, png in pngs.items():
        check_tab(tab, imread(png))


def test_a_page_without_data_fails_every_tab_check() -> None:
    blank = np.full((HEIGHT, WIDTH, 4), 0.98)  # the viewer's light background, nothing drawn
    for tab in TABS:
        with pytest.raises(AssertionError, match=tab):
            check_tab(tab, blank)


def _varint(value: int) -> bytes:
    out = b""
    while True:
        byte, value = value & 0x7F, value >> 7
        out += bytes([byte | (0x80 if value else 0)])
        if not value:
            return out


def _message(*fields: tuple[int, int | bytes]) -> bytes:
    out = b""
    for number, value in fields:
        if isinstance(value, int):
            out += _varint(number << 3) + _varint(value % (1 << 64))
        else:
            out += _varint(number << 3 | 2) + _varint(len(value)) + value
    return out


def test_the_viewer_state_gives_each_timeline_range() -> None:
    """The shape of rerun 0.41's GetStateResponse timeline entries, nested as the viewer
    nests them (recording, then its timelines), negative durations included."""

    def timeline(name: str, kind: int, low: int, high: int) -> bytes:
        return _message((1, _message((1, name.encode()))), (2, kind),
                        (3, _message((1, low), (2, high))))

    recording = _message((1, b"Recording:origami_twin:1"),
                         (2, timeline("bag_time", 3, 1_700_000_000_000_000_000,
                                      1_700_000_001_500_000_000)),
                         (2, timeline("time_since_release", 2, -200_000_000, 1_300_000_000)))
    state = _message((1, b"about:recording?app_id=origami_twin"), (3, recording))
    assert _tool().timeline_ranges(state) == {
        "bag_time": (1_700_000_000_000_000_000, 1_700_000_001_500_000_000),
        "time_since_release": (-200_000_000, 1_300_000_000),
    }
    assert _tool().timeline_ranges(b"\xff\xff not a message") == {}
