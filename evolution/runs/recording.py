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
from shepherd_pymunk.controllers.loading import program_from_text
from shepherd_pymunk.engines.simulate import run_episodes
from shepherd_pymunk.pictures.recording import EvolutionRecording, record_episodes
from shepherd_pymunk.scenario.schema import Scenario

from ..gp.algorithm import State
from ..gp.primitives import Individual, encode, language
from ..gp.streams import REPLAY_STREAM

EVOLUTION_RECORDING = "evolution.rrd"
BEST_RECORDING = "best.rrd"
STATISTICS = ("max", "mean", "size_mean", "size_max")


class RunRecording:
    """A run directory's recordings. Called after every generation (before the checkpoint is
    saved), it notes the generation's best program; `write_evolution` then writes
    evolution.rrd whole from the noted programs and the logbook, so that a run resumed
    any number of times records what an uninterrupted one does. `finish` adds best.rrd."""

    def __init__(self, run: Path, scenario: Scenario, bests: tuple[str, ...]) -> None:
        self.run, self.scenario = run, scenario
        self.bests = list(bests)  # the best program of each generation so far ("": unknown)

    def __call__(self, state: State) -> None:
        """Note the best program of the generation just evaluated."""
        del self.bests[state.generation :]  # generations a killed session had noted, redone
        self.bests.append(str(state.best))

    def bests_until(self, generation: int) -> tuple[str, ...]:
        """The noted best programs of generations 0 to `generation`: what the checkpoint keeps."""
        return tuple(self.bests[: generation + 1])

    def write_evolution(self, state: State, *, finished: bool) -> None:
        """evolution.rrd up to `state`: the statistics of every generation and the best of every
        `recording.every`-th generation replayed (and of the last, once the run is `finished`)."""
        every, last = self.scenario.recording.every, state.generation
        with EvolutionRecording(
            self.scenario, self.run / EVOLUTION_RECORDING, title=f"{self.scenario.name} evolution"
        ) as recording:
            for row in state.logbook:
                recording.log_generation(int(row["generation"]), {name: float(row[name]) for name in STATISTICS})
            for generation, text in enumerate(self.bests[: last + 1]):
                if text and (generation % every == 0 or (finished and generation == last)):
                    program = program_from_text(text, self.scenario)
                    replay = run_episodes(self.scenario, program, 1, stream=REPLAY_STREAM, trajectories=True)
                    recording.log_replay(generation, text, replay.trajectories)  # type: ignore[arg-type]

    def finish(self, best: Individual, state: State) -> None:
        """Write best.rrd for the run's best, and evolution.rrd of the finished run."""
        episodes = self.scenario.recording.best_episodes
        lang = language(self.scenario)
        result = run_episodes(self.scenario, encode(best, lang), episodes, stream=REPLAY_STREAM, trajectories=True)
        record_episodes(
            self.scenario,
            result.trajectories,  # type: ignore[arg-type]
            self.run / BEST_RECORDING,
            title=f"{self.scenario.name}: best program",
            program_text=str(best),
        )
        self.write_evolution(state, finished=True)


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
