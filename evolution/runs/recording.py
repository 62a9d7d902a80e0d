"""The recordings of a run: `evolution.rrd` (statistics every generation, the best of the
generation replayed every `recording.every` generations) and `best.rrd` (the run's best
program on `recording.best_episodes` episodes; of a coevolution run, `record_pair`: the
final best dog against the final best sheep, the sheep program's force drawn).

Replays run on the scenario's engine from fixed seeds (streams.REPLAY_STREAM), so the
replays of different generations show different programs on the same starts.
"""

from __future__ import annotations

from pathlib import Path

from shepherd_pymunk.controllers.kinds import Controller
from shepherd_pymunk.engines.simulate import run_episodes
from shepherd_pymunk.pictures.recording import EvolutionRecording, record_episodes
from shepherd_pymunk.scenario.schema import Scenario

from ..gp.algorithm import Evolution, State
from ..gp.primitives import Individual, encode
from ..gp.streams import REPLAY_STREAM

EVOLUTION_RECORDING = "evolution.rrd"
BEST_RECORDING = "best.rrd"
STATISTICS = ("max", "mean", "size_mean", "size_max")


class RunRecording:
    """A run directory's recordings; call it after every generation, then `finish`."""

    def __init__(self, run: Path, scenario: Scenario, evolution: Evolution, resumed: State | None) -> None:
        self.run, self.scenario, self.lang = run, scenario, evolution.language
        self.finished = evolution.finished
        self.evolution = EvolutionRecording(scenario, run / EVOLUTION_RECORDING, title=f"{scenario.name} evolution")
        for row in resumed.logbook if resumed else ():  # earlier generations' statistics; their replays are gone
            self._statistics(row)

    def __call__(self, state: State) -> None:
        """Record the generation just evaluated."""
        self._statistics(state.row)
        generation = state.generation
        if generation % self.scenario.recording.every == 0 or self.finished(state):
            best = state.best
            replay = run_episodes(self.scenario, encode(best, self.lang), 1, stream=REPLAY_STREAM, trajectories=True)
            self.evolution.log_replay(generation, str(best), replay.trajectories)  # type: ignore[arg-type]

    def _statistics(self, row: dict) -> None:
        self.evolution.log_generation(int(row["generation"]), {name: float(row[name]) for name in STATISTICS})

    def finish(self, best: Individual) -> None:
        """Write best.rrd for the run's best and close evolution.rrd."""
        episodes = self.scenario.recording.best_episodes
        result = run_episodes(self.scenario, encode(best, self.lang), episodes, stream=REPLAY_STREAM, trajectories=True)
        record_episodes(
            self.scenario,
            result.trajectories,
            self.run / BEST_RECORDING,  # type: ignore[arg-type]
            title=f"{self.scenario.name}: best program",
            program_text=str(best),
        )
        self.evolution.close()

    def close(self) -> None:
        """Write evolution.rrd as far as the run got (after an interruption)."""
        self.evolution.close()

    def abort(self) -> None:
        """Discard evolution.rrd's new recording (after a failure): the file stays as it was."""
        self.evolution.abort()


def record_pair(run: Path, scenario: Scenario, dog: Controller, sheep: Controller, texts: tuple[str, str]) -> None:
    """best.rrd of a coevolution run: `dog` against `sheep` (their program texts `texts`) on
    `recording.best_episodes` replay episodes, with the force the sheep program adds drawn."""
    episodes = scenario.recording.best_episodes
    result = run_episodes(scenario, dog, episodes, stream=REPLAY_STREAM, trajectories=True, sheep=sheep)
    record_episodes(
        scenario,
        result.trajectories,  # type: ignore[arg-type]
        run / BEST_RECORDING,
        title=f"{scenario.name}: the best dog against the best sheep",
        program_text=f"dog: {texts[0]}\n\nsheep: {texts[1]}",
        controller=dog,
        sheep_controller=sheep,
    )
