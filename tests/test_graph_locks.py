"""Domain lock files: a private folder of the user's, opened without following symlinks."""

from __future__ import annotations

import os
from pathlib import Path

import pytest
from origami_twin import graph


@pytest.fixture
def private_tmp(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> Path:
    monkeypatch.delenv("XDG_RUNTIME_DIR", raising=False)
    monkeypatch.setenv("TMPDIR", str(tmp_path))
    return tmp_path / f"origami_twin-{os.getuid()}"


def test_the_lock_folder_is_private(private_tmp: Path) -> None:
    with graph.claim_domain() as domain:
        assert domain in graph.DOMAIN_POOL
        assert (private_tmp / f"{domain}.lock").is_file()
    assert private_tmp.stat().st_mode & 0o777 == 0o700


def test_a_planted_symlink_is_never_followed(private_tmp: Path, tmp_path: Path) -> None:
    private_tmp.mkdir(mode=0o700)
    victim = tmp_path / "victim.txt"
    victim.write_text("precious")
    first = graph.DOMAIN_POOL[os.getpid() % len(graph.DOMAIN_POOL)]
    (private_tmp / f"{first}.lock").symlink_to(victim)
    with graph.claim_domain() as domain:
        assert domain != first  # that id is skipped, not opened through the link
    assert victim.read_text() == "precious"


def test_a_folder_open_to_others_is_refused(private_tmp: Path) -> None:
    private_tmp.mkdir()
    private_tmp.chmod(0o777)
    with pytest.raises(graph.UnsafeLockDirError, match="private directory"), graph.claim_domain():
        pass


def test_a_symlinked_folder_is_refused(private_tmp: Path, tmp_path: Path) -> None:
    elsewhere = tmp_path / "elsewhere"
    elsewhere.mkdir(mode=0o700)
    private_tmp.symlink_to(elsewhere)
    with pytest.raises(graph.UnsafeLockDirError), graph.claim_domain():
        pass
