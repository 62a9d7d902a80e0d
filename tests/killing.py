"""Kill -9 a run at random points, resuming it after each kill: the driver of
test_run_record.py's kill test, run as a script in a fresh interpreter.

    python tests/killing.py SCENARIO RUN REFERENCE KILLS SEED

Each session is a child forked from this process (which has imported everything and run
nothing, so the child starts at once). A session is killed with SIGKILL either at its k-th
file replacement (just before it, when the temporary file is complete but not in place,
or just after) or after a random delay; the next session resumes the run (or starts it
again, when nothing was saved). After KILLS kills, a last session finishes the run, and
an uninterrupted run is made in REFERENCE. Prints one JSON list, a row per session: how it
ended ("killed" or its exit status), the generation then saved (-1: none) and whether the
run had finished (its summary.json written).
"""

from __future__ import annotations

import json
import os
import random
import signal
import sys
import time
from pathlib import Path

from evolution import run
from evolution.cli import run_command
from evolution.runs.rundir import SUMMARY, holds_run, load_checkpoint

MOST_WRITES = 6  # a kill at the k-th replacement, k up to this: a generation makes four
LONGEST_DELAY = 0.8  # seconds: a few generations of the test's scenario


def _die_at_write(write: int, before: bool) -> None:
    """From now on, SIGKILL this process at its `write`-th os.replace (before or after it)."""
    replace, count = os.replace, [0]

    def replacing(source: str, target: str) -> None:
        count[0] += 1
        if before and count[0] == write:
            os.kill(os.getpid(), signal.SIGKILL)
        replace(source, target)
        if count[0] == write:
            os.kill(os.getpid(), signal.SIGKILL)

    os.replace = replacing  # type: ignore[assignment]


def session(argv: list[str], write: int | None = None, before: bool = False, delay: float | None = None) -> str:
    """Run `python -m evolution.run argv` in a forked child, killed as asked; how it ended."""
    child = os.fork()
    if child == 0:
        status = 1
        try:
            if write is not None:
                _die_at_write(write, before)
            run_command(run.main, argv)
        except SystemExit as exit_:
            status = exit_.code if isinstance(exit_.code, int) else 1
        finally:
            os._exit(status)
    if delay is not None:
        time.sleep(delay)
        os.kill(child, signal.SIGKILL)
    _, status = os.waitpid(child, 0)
    if os.WIFSIGNALED(status) and os.WTERMSIG(status) == signal.SIGKILL:
        return "killed"
    return str(os.waitstatus_to_exitcode(status))


def main() -> None:
    scenario, folder, reference, kills, seed = sys.argv[1:6]
    rng = random.Random(int(seed))
    run_folder = Path(folder)

    def arguments() -> list[str]:
        start = [scenario, "--out", folder] if not holds_run(run_folder) else ["--resume", folder]
        return [*start, "--quiet"]

    def saved() -> int:
        return load_checkpoint(run_folder, None).state.generation if holds_run(run_folder) else -1

    rows = []
    for kill in range(int(kills)):
        if kill % 2:
            ending = session(arguments(), delay=rng.uniform(0.0, LONGEST_DELAY))
        else:
            ending = session(arguments(), write=rng.randint(1, MOST_WRITES), before=rng.random() < 0.5)
        rows.append([ending, saved(), (run_folder / SUMMARY).is_file()])
    rows.append([session(arguments()), saved(), (run_folder / SUMMARY).is_file()])
    rows.append([session([scenario, "--out", reference, "--quiet"]), -1, True])
    print(json.dumps(rows))


if __name__ == "__main__":
    main()
