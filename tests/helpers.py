"""Helpers the test files share (imported as `from helpers import ...`; fixtures live in
conftest.py): scenarios from keyword data, the small scenarios the command tests run, the
three-dog world, random streams, what a run computed."""

from __future__ import annotations

import subprocess
import sys
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any

import numpy as np
import pytest
import yaml

from evolution.cli import run_command
from shepherd_pymunk.scenario.loading import load_scenario
from shepherd_pymunk.scenario.schema import Scenario, parse_scenario

#: The shipped scenario files.
SCENARIOS = Path(__file__).resolve().parent.parent / "scenarios"

#: The paper's three-dog world (scenarios/paper/three_dogs.yaml: 3 dogs, every feature group), as
#: the keyword data in which it differs from the defaults.
MULTI_DOG: dict[str, Any] = load_scenario(SCENARIOS / "paper" / "three_dogs.yaml").model_dump(
    mode="json", exclude_defaults=True
)


#: The dogs' memory (`rules.dog_features`' argument) for calls in a world that does not read
#: it, rows for up to 16 dogs.
NO_MEMORY = np.zeros((16, 3))


def make_scenario(**data: Any) -> Scenario:
    """A validated scenario from keyword data (nested dicts), the paper's defaults elsewhere."""
    return parse_scenario(data, source="<test>")


def rng(seed: int) -> np.ndarray:
    """A fresh one-element SplitMix64 state, as the rule functions take it."""
    return np.array([seed], dtype=np.uint64)


def python_output(code: str, *args: str) -> str:
    """What `python -c code args...` prints, run in a fresh interpreter (it must succeed)."""
    return subprocess.run([sys.executable, "-c", code, *args], capture_output=True, text=True, check=True).stdout


def write_scenario(folder: Path, data: dict[str, Any]) -> Path:
    """`data` as the scenario file `<folder>/<data's name>.yaml` (default name `small`)."""
    path = folder / f"{data.get('name', 'small')}.yaml"
    path.write_text(yaml.safe_dump(data), encoding="utf-8")
    return path


#: A run of a few seconds: what the command tests evolve (several times over, in a sweep).
TINY: dict[str, Any] = {
    "name": "tiny",
    "simulation": {"steps": 60},
    "episodes": 2,
    "gp": {
        "population": 8,
        "generations": 3,
        "final_episodes": 30,
        "validation_episodes": 10,
        "shared_episodes": True,
        "tournament_size": 3,
    },
}


def untimed(logbook: list[dict[str, Any]]) -> list[dict[str, Any]]:
    """Logbook rows without their timings: what two runs of the same search share."""
    return [{key: value for key, value in row.items() if key != "seconds"} for row in logbook]


def trace(state: Any) -> tuple[list[dict[str, Any]], list[str]]:
    """What a run computed (an `evolution.State`): its logbook without timings, and its hall of fame."""
    return untimed(state.logbook), [str(individual) for individual in state.hall_of_fame]


def rrd_contents(path: Path) -> dict[tuple[str, str, str], list[tuple[Any, str]]]:
    """What a Rerun recording holds, as {(entity, timeline or "static", component): sorted
    (time, value) pairs}: the data of its recording store, without what rerun stamps on
    it (row ids, the start time), so that two recordings of the same data compare equal."""
    from rerun.chunk import RrdReader

    contents: dict[tuple[str, str, str], list[tuple[Any, str]]] = {}
    for chunk in RrdReader(path).stream().to_chunks():
        if chunk.entity_path == "/__properties":  # the recording's start time
            continue
        batch = chunk.to_record_batch()
        names = [name for name in batch.schema.names if not name.startswith("rerun.")]
        timelines = [name for name in names if ":" not in name] or ["static"]
        for timeline in timelines:
            times = [None] * batch.num_rows if timeline == "static" else batch.column(timeline).to_pylist()
            for component in (name for name in names if ":" in name):
                pairs = contents.setdefault((chunk.entity_path, timeline, component), [])
                pairs += [(t, repr(v)) for t, v in zip(times, batch.column(component).to_pylist()) if v is not None]
    return {key: sorted(pairs, key=lambda pair: (pair[0] is not None, pair)) for key, pairs in contents.items()}


def failure(main: Callable[[Sequence[str] | None], int], argv: list[str], capsys: pytest.CaptureFixture[str]) -> str:
    """The one error line a command prints as it exits with status 2."""
    with pytest.raises(SystemExit) as exit_:
        run_command(main, argv)
    error = capsys.readouterr().err
    assert exit_.value.code == 2, error
    assert error.startswith("error: ") and error.count("\n") == 1 and "Traceback" not in error, error
    return error
