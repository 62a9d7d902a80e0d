"""The Python API page's examples (docs/python-api.md) run as written, so they cannot rot."""

from __future__ import annotations

import re
import shutil
from pathlib import Path

import pytest

REPOSITORY = Path(__file__).resolve().parent.parent
PAGE = REPOSITORY / "docs" / "python-api.md"


def python_examples() -> list[str]:
    """The ```python blocks of docs/python-api.md."""
    return re.findall(r"```python\n(.*?)```", PAGE.read_text(encoding="utf-8"), flags=re.DOTALL)


def test_the_python_api_page_has_examples() -> None:
    assert len(python_examples()) >= 2


@pytest.mark.slow
@pytest.mark.parametrize("index", range(len(python_examples())))
def test_a_python_api_example_runs(index: int, tmp_path: Path, monkeypatch: pytest.MonkeyPatch, compiled: None) -> None:
    shutil.copytree(REPOSITORY / "scenarios", tmp_path / "scenarios")
    monkeypatch.chdir(tmp_path)  # the examples name paths relative to the repository
    namespace: dict = {}
    exec(compile(python_examples()[index], f"docs/python-api.md example {index}", "exec"), namespace)
    if "run" in namespace:  # the evolution example: its run folder holds the run
        assert (tmp_path / "runs" / "from-python" / "summary.json").is_file()
        assert namespace["run"].best_text == (tmp_path / "runs" / "from-python" / "best.txt").read_text().strip()
