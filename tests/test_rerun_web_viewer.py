"""The .rrd opens in Rerun's web viewer with its default blueprint, and every tab draws its data:
served on 127.0.0.1 by ``rerun --web-viewer``, each tab screenshotted in headless Chromium
(software WebGL) by tools/screenshot_rrd.py --tab, and each screenshot must hold the palette
colours its views plot (or, for the text tabs, rendered text). The recording is the SYNTHETIC
trial of tests/test_compare_session.py. Screenshots are kept in $ORIGAMI_SCREENSHOT_DIR when
set (docs/review/ holds the reviewed ones)."""

from __future__ import annotations

import importlib.util
import os
import shutil
from pathlib import Path

import numpy as np
import pytest
from matplotlib.image import imread
from origami_msgs_py import palette
from origami_sim.compare.rerun_log import TABS
from test_compare_session import run_session, synthetic_trial

REPO = Path(__file__).resolve().parents[1]

pytestmark = pytest.mark.slow


def _tool():
    spec = importlib.util.spec_from_file_location(
        "screenshot_rrd", REPO / "tools" / "screenshot_rrd.py"
    )
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def _has_color(image: np.ndarray, rgb: tuple[int, int, int], tolerance: int = 12) -> int:
    pixels = (image[..., :3] * 255).round().astype(int)
    return int(np.all(np.abs(pixels - np.array(rgb)) <= tolerance, axis=-1).sum())


# Software WebGL on a loaded 2-core machine draws in 10-40 s, so this check is opt-in (it would
# make the suite's outcome depend on machine load): ORIGAMI_WEB_VIEWER_TEST=1 make test.
@pytest.mark.skipif(
    os.environ.get("ORIGAMI_WEB_VIEWER_TEST") != "1",
    reason="web-viewer screenshot is opt-in: set ORIGAMI_WEB_VIEWER_TEST=1",
)
@pytest.mark.skipif(
    shutil.which("chromium") is None, reason="chromium not installed (apt-get install -y chromium)"
)
def test_web_viewer_draws_every_tab(tmp_path: Path) -> None:
    rrd = tmp_path / "synthetic.rrd"
    run_session(synthetic_trial(), rrd)
    keep = os.environ.get("ORIGAMI_SCREENSHOT_DIR")
    folder = Path(keep) if keep else tmp_path
    expected = {
        "Hinge states": (palette.MEASURED, palette.A_PRIORI),
        "Residuals": (palette.RESIDUAL,),
        "Pose errors": (palette.RESIDUAL,),
        "Root body": (palette.MEASURED, palette.A_PRIORI),
        "Constraint & energy": (palette.A_PRIORI,),
    }
    tool = _tool()
    for tab in TABS:
        name = tab.replace(" ", "_").replace("&", "and")
        png = tool.screenshot(rrd, folder / f"synthetic_{name}.png", settle_s=30.0, tab=tab)
        image = imread(png)
        assert image.shape[:2] == (1000, 1600)
        for rgb in expected.get(tab, ()):
            assert _has_color(image, rgb) > 200, f"{tab}: nothing drawn in {rgb}"
        if tab in ("Summary", "Metrics"):  # rendered text: many dark glyph pixels
            dark = (image[..., :3].mean(axis=-1) < 0.3).sum()
            assert dark > 2000, f"{tab}: no text rendered"
