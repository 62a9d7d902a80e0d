"""A full disk while a recording is written: one line naming the file and the reason, exit
status 2, no traceback, and nothing left behind: on a small tmpfs where the machine lets a
test mount one, and with the error injected everywhere else."""

from __future__ import annotations

import errno
import os
import subprocess
from collections.abc import Iterator
from pathlib import Path

import pytest
from helpers import TINY, write_scenario

from evolution import replay, run
from evolution.cli import run_command
from shepherd_pymunk.pictures import recording

pytestmark = pytest.mark.usefixtures("compiled")  # every test here runs compiled code

FULL = "No space left on device"


@pytest.fixture
def small_disk(tmp_path: Path) -> Iterator[Path]:
    """A 200 kB tmpfs, unmounted afterwards; the test is skipped where mounting is not allowed."""
    disk = tmp_path / "disk"
    disk.mkdir()
    mounted = subprocess.run(["mount", "-t", "tmpfs", "-o", "size=200k", "tmpfs", str(disk)], capture_output=True)
    if mounted.returncode != 0:
        pytest.skip("this machine does not let the test mount a tmpfs")
    yield disk
    subprocess.run(["umount", str(disk)], check=True)


@pytest.mark.parametrize("which", ["replay", "run"])
def test_a_full_tmpfs(which: str, small_disk: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    scenario = str(write_scenario(tmp_path, TINY))
    if which == "replay":  # 20 episodes: a recording larger than the disk
        argv = [scenario, "--controller", "simple-dog", "--episodes", "20", "--out", str(small_disk / "x.rrd")]
    else:  # the checkpoints fit, evolution.rrd does not
        argv = [scenario, "--out", str(small_disk / "run"), "--quiet"]
    with pytest.raises(SystemExit) as exit_:
        run_command(replay.main if which == "replay" else run.main, argv)
    done = capsys.readouterr()
    assert exit_.value.code == 2, done.err
    assert done.err.count("\n") == 1 and done.err.startswith("error: ") and FULL in done.err, done.err
    assert str(small_disk) in done.err and ".rrd: cannot write" in done.err and "wrote" not in done.out
    left = [path.name for path in small_disk.rglob("*")]
    assert not [name for name in left if name.endswith((".tmp", ".rrd"))], left


def test_a_recording_on_a_full_disk(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    """The disk fills while the recording's bytes are written: the file is not made."""
    real = Path.write_bytes

    def write_bytes(path: Path, data: bytes) -> int:
        real(path, data[: len(data) // 2])
        raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC))

    monkeypatch.setattr(recording.Path, "write_bytes", write_bytes)
    out = tmp_path / "x.rrd"
    with pytest.raises(SystemExit) as exit_:
        run_command(replay.main, [str(write_scenario(tmp_path, TINY)), "--controller", "simple-dog", "--out", str(out)])
    printed = capsys.readouterr()
    assert exit_.value.code == 2 and printed.err == f"error: {out}: cannot write ({FULL})\n"
    assert "wrote" not in printed.out
    assert sorted(path.name for path in tmp_path.iterdir()) == ["tiny.yaml"]


def test_a_recording_that_does_not_read_back_whole_is_not_kept(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    """A recording cut short (what a failing writer leaves: no footer) fails its check."""
    real = recording.write_rrd
    monkeypatch.setattr(recording, "write_rrd", lambda path, data: real(path, data[:-100]))
    out = tmp_path / "run"
    with pytest.raises(SystemExit) as exit_:
        run_command(run.main, [str(write_scenario(tmp_path, TINY)), "--out", str(out), "--quiet"])
    error = capsys.readouterr().err
    assert exit_.value.code == 2 and error.count("\n") == 1 and "Traceback" not in error
    assert f"{out / 'best.rrd'}: the recording does not read back whole" in error
    assert not (out / "best.rrd").exists() and not [p for p in out.iterdir() if p.name.endswith(".tmp")]
