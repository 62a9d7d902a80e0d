"""Every way an output path can fail, in every command that writes: one line naming the
path and what is wrong, exit status 2, no traceback, and nothing half-written."""

from __future__ import annotations

import errno
import os
from pathlib import Path

import pytest
from helpers import failure

from evolution import paper, render, replay, run
from shepherd_pymunk.outputs import atomic

pytestmark = pytest.mark.usefixtures("compiled")  # every test here runs compiled code

# A folder nobody may create anything in, not even root.
UNWRITABLE = Path("/sys/shepherd-gp-test")


def files_below(folder: Path) -> set[str]:
    return {str(path.relative_to(folder)) for path in folder.rglob("*")}


def outputs(tmp_path: Path) -> dict[str, tuple[Path, str]]:
    """Each class of bad output path, with the words its error must contain."""
    a_file = tmp_path / "a-file"
    a_file.write_text("not a folder\n", encoding="utf-8")
    return {
        "existing file": (a_file, "is a file, not a folder"),
        "under a file": (a_file / "inside", "a-file is a file"),
        "unwritable folder": (UNWRITABLE / "inside", "cannot create the folder"),
    }


@pytest.mark.parametrize("case", ["existing file", "under a file", "unwritable folder"])
def test_a_run_folder_that_cannot_be_written(
    case: str, tmp_path: Path, tiny_file: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    out, words = outputs(tmp_path)[case]
    before = files_below(tmp_path)
    error = failure(run.main, [str(tiny_file), "--out", str(out), "--quiet"], capsys)
    assert str(out) in error and words in error
    assert files_below(tmp_path) == before


def test_a_run_folder_holding_another_run(tmp_path: Path, tiny_file: Path, capsys: pytest.CaptureFixture[str]) -> None:
    out = tmp_path / "run"
    assert run.main([str(tiny_file), "--out", str(out), "--quiet"]) == 0
    before = {name: (out / name).read_bytes() for name in ("best.txt", "logbook.json", "summary.json")}
    error = failure(run.main, [str(tiny_file), "--out", str(out), "--quiet"], capsys)
    assert f"{out}: already holds a run" in error
    assert before == {name: (out / name).read_bytes() for name in before}


@pytest.mark.parametrize("failing_write", [1, 4])
def test_a_full_disk(
    failing_write: int,
    tmp_path: Path,
    tiny_file: Path,
    capsys: pytest.CaptureFixture[str],
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    """The disk fills up at the first write, or in the middle of the run: the error names the
    file, and what is on disk is whole (an earlier checkpoint, never part of one)."""
    writes = []
    real_fsync = os.fsync

    def fsync(descriptor: int) -> None:
        writes.append(descriptor)
        if len(writes) >= failing_write:
            raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC))
        real_fsync(descriptor)

    monkeypatch.setattr(atomic.os, "fsync", fsync)
    out = tmp_path / "run"
    error = failure(run.main, [str(tiny_file), "--out", str(out), "--quiet"], capsys)
    assert "No space left on device" in error and str(out) in error
    assert not [name for name in files_below(tmp_path) if name.endswith(".tmp")]
    if failing_write > 1:
        monkeypatch.setattr(atomic.os, "fsync", real_fsync)
        assert run.main(["--resume", str(out), "--quiet"]) == 0  # what was written is whole


@pytest.mark.parametrize("case", ["existing folder", "under a file", "unwritable folder"])
@pytest.mark.parametrize("command", ["replay", "render"])
def test_a_recording_or_picture_that_cannot_be_written(
    command: str, case: str, tmp_path: Path, tiny_file: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    suffix = ".rrd" if command == "replay" else ".png"
    a_file = tmp_path / "a-file"
    a_file.write_text("x\n", encoding="utf-8")
    (tmp_path / f"folder{suffix}").mkdir()
    out, words = {
        "existing folder": (tmp_path / f"folder{suffix}", "is a folder, not a file"),
        "under a file": (a_file / f"x{suffix}", "a-file is a file"),
        "unwritable folder": (UNWRITABLE / f"x{suffix}", "cannot create the folder"),
    }[case]
    main = replay.main if command == "replay" else render.main
    before = files_below(tmp_path)
    error = failure(main, [str(tiny_file), "--controller", "simple-dog", "--out", str(out)], capsys)
    assert str(out) in error and words in error
    assert files_below(tmp_path) == before


@pytest.mark.parametrize("case", ["existing file", "under a file", "unwritable folder"])
def test_a_report_folder_that_cannot_be_written(case: str, tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    out, words = outputs(tmp_path)[case]
    before = files_below(tmp_path)
    error = failure(paper.main, ["--quick", "--out", str(out)], capsys)
    assert str(out) in error and words in error
    assert files_below(tmp_path) == before
