"""The .rrd opens in Rerun's web viewer with its default blueprint: served on 127.0.0.1 by
``rerun --web-viewer``, screenshotted in headless Chromium (software WebGL) by
tools/screenshot_rrd.py. The recording is the SYNTHETIC trial of tests/test_compare_session.py."""

from __future__ import annotations

import importlib.util
import os
import shutil
from pathlib import Path

import numpy as np
import pytest
from matplotlib.image import imread
from origami_sim.compare.rerun_log import COLORS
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
def test_web_viewer_draws_the_default_blueprint(tmp_path: Path) -> None:
    rrd = tmp_path / "synthetic.rrd"
    run_session(synthetic_trial(), rrd)
    png = _tool().screenshot(rrd, tmp_path / "synthetic.png", settle_s=30.0)  # busy CPUs draw slowly
    image = imread(png)
    assert image.shape[:2] == (1000, 1600)
    # The hinge-state plots are drawn: measured (blue) and predicted (orange) series lines.
    assert _has_color(image, COLORS["predicted"]) > 200
    assert _has_color(image, COLORS["measured"]) > 200
