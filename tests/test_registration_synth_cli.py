"""origami_synth's rig-variant options refuse bad values with one line, before simulating."""

from __future__ import annotations

import re
from pathlib import Path

import pytest
from origami_sim.cli.synth import main
from origami_sim.synthetic.rigs import RigVariant


@pytest.mark.parametrize(
    ("extra", "message"),
    [
        (["--sector-angle", "120"], r"sector angle must be in \(0, 90\] deg, got 120"),
        (["--deployment-duration", "-1"], "--deployment-duration must be > 0"),
    ],
)
def test_bad_rig_options_exit_2_with_the_reason(
    extra: list[str], message: str, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    assert main(["--out", str(tmp_path), "--trial", "cup_up_01", *extra]) == 2
    err = capsys.readouterr().err
    assert err.startswith("origami_synth: error:")
    assert re.search(message, err)
    assert not any(tmp_path.iterdir())


def test_the_variant_names_topics_and_frames_as_the_drivers_do() -> None:
    tracker = RigVariant(subjects="per_panel")
    assert tracker.topic("P3") == "/vicon/panel3/panel3"
    assert RigVariant(subjects="per_panel", message="tf").topic("P3") == "/tf"
    assert RigVariant(subjects="per_panel", message="tf").child_frame("P3") == "panel3/panel3"
    assert RigVariant(message="pose").topic("P2") == "/vrpn_mocap/origami_P2/pose"
    assert RigVariant(subjects="per_panel", message="pose").topic("P2") == "/vrpn_mocap/panel2/pose"
    assert RigVariant().is_default and not tracker.is_default
    with pytest.raises(ValueError, match="message must be one of"):
        RigVariant(message="odometry")
