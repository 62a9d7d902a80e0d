"""Benchmarks: prints figures, asserts nothing. The machine may be shared and noisy, so
every figure is the median of several repeats, and ratios are given where they matter.

    python tools/bench.py                 # every section
    python tools/bench.py kernel pymunk   # some sections
    python tools/bench.py --repeats 7 kernel

Sections: kernel (ms per episode, wall and CPU, 20 sheep, 1 dog, 500 steps, simple-dog and a random
depth-10 tree, 1 thread and all threads), pymunk (the same on the pymunk engine),
generation (seconds per generation of the one-dog evolution, population 250 x 10
episodes, breeding and encoding included), recording (seconds to write best.rrd and the
overhead of evolution.rrd per generation), env (steps per second of the Gymnasium
environment, one episode, and of the vector environment, 256 episodes a step, on 1 thread
and all threads; the captured and the shaped reward taking turns, median and range and
their ratio; the dog at rest, so no episode ends early), worlds (CPU ms per episode on 1
thread of each world of scenarios/future/ against the paper's, interleaved, with rand-dog,
whose episodes all run their 500 steps, and strombom), sheep (CPU ms per episode on 1
thread of the paper's sheep against a random depth-10 sheep program, interleaved, with
rand-dog and simple-dog), obstacles (CPU ms per episode on 1 thread of each one-dog world of
scenarios/obstacles/ and of a world of ten fence segments with the path features, against the
paper's, interleaved, with rand-dog).
"""

from __future__ import annotations

import argparse
import random
import statistics
import tempfile
import time
from collections.abc import Callable, Sequence
from functools import partial
from pathlib import Path
from typing import Any

import numba
import numpy as np

from shepherd_pymunk.controllers.kinds import Controller
from shepherd_pymunk.controllers.loading import load_controller
from shepherd_pymunk.controllers.program import Program
from shepherd_pymunk.engines.episodes import NEVER
from shepherd_pymunk.engines.simulate import run_episodes
from shepherd_pymunk.scenario.loading import load_scenario
from shepherd_pymunk.scenario.schema import Scenario
from shepherd_pymunk.world.geometry import build_world

REPOSITORY = Path(__file__).resolve().parent.parent
ONE_DOG = REPOSITORY / "scenarios" / "one_dog.yaml"


def median_times(action: Callable[[], object], repeats: int) -> tuple[float, float]:
    """Median wall time and median process CPU time of `repeats` calls of `action`, after
    one warm-up call. CPU time leaves out what a virtual machine's host steals."""
    action()
    walls, cpus = [], []
    for _ in range(repeats):
        wall, cpu = time.perf_counter(), time.process_time()
        action()
        walls.append(time.perf_counter() - wall)
        cpus.append(time.process_time() - cpu)
    return statistics.median(walls), statistics.median(cpus)


def median_seconds(action: Callable[[], object], repeats: int) -> float:
    """Median wall time of `repeats` calls of `action`, after one warm-up call."""
    return median_times(action, repeats)[0]


def random_deep_tree(scenario: Scenario, depth: int = 10, seed: int = 7, agent: str = "dog") -> Program:
    """A grown random tree of the evolution's language (a dog's, or a sheep program's) whose
    depth is exactly `depth`."""
    from evolution.gp.operators import grown_tree, node_depths
    from evolution.gp.primitives import encode, language

    lang = language(scenario, agent)  # type: ignore[arg-type]
    rng = random.Random(seed)
    while True:
        tree = grown_tree(lang, rng, depth, scenario.gp.grow_leaf_probability)
        if max(node_depths(tree)) == depth:
            return encode(tree, lang)


def controllers(scenario: Scenario) -> dict[str, Program]:
    """The programs every engine section runs."""
    return {"simple-dog": load_controller("simple-dog", scenario), "random depth-10": random_deep_tree(scenario)}


def bench_kernel(scenario: Scenario, repeats: int) -> None:
    """ms per episode of the batch engine, one thread and every thread, in wall time and in
    CPU time per thread."""
    episodes = 4000
    threads = numba.config.NUMBA_NUM_THREADS
    print(f"kernel engine: {episodes} episodes a call, median of {repeats}; wall (CPU per thread)")
    for name, program in controllers(scenario).items():
        row = []
        for count in sorted({1, threads}):
            numba.set_num_threads(count)
            wall, cpu = median_times(lambda: run_episodes(scenario, program, episodes, seed=3), repeats)
            row.append((count, 1000 * wall / episodes, 1000 * cpu / count / episodes))
        numba.set_num_threads(threads)
        figures = ", ".join(
            f"{ms:.3f} ({cpu_ms:.3f}) ms/episode on {count} thread{'s' if count > 1 else ''}"
            for count, ms, cpu_ms in row
        )
        speedup = f" (x{row[0][1] / row[-1][1]:.2f} with {threads} threads)" if len(row) > 1 else ""
        print(f"  {name:16s} {figures}{speedup}  [{len(program)} nodes]")


def bench_pymunk(scenario: Scenario, repeats: int) -> None:
    """ms per episode of the pymunk engine, and its ratio to the kernel on one thread."""
    episodes = 20
    print(f"pymunk engine: {episodes} episodes a call, median of {repeats}")
    numba.set_num_threads(1)
    for name, program in controllers(scenario).items():
        pymunk_ms = (
            1000
            * median_seconds(lambda: run_episodes(scenario, program, episodes, seed=3, engine="pymunk"), repeats)
            / episodes
        )
        kernel_ms = 1000 * median_seconds(lambda: run_episodes(scenario, program, 400, seed=3), repeats) / 400
        print(f"  {name:16s} {pymunk_ms:.2f} ms/episode (x{pymunk_ms / kernel_ms:.0f} the kernel on one thread)")
    numba.set_num_threads(numba.config.NUMBA_NUM_THREADS)


class _TimedBackend:
    """The local backend, adding up the wall time spent inside the engine."""

    def __init__(self, scenario: Scenario) -> None:
        from evolution.gp.fitness import LocalBackend

        self.backend = LocalBackend(scenario)
        self.seconds = 0.0

    def capture_frames(self, programs: Sequence[Program], episode_program: np.ndarray, seeds: np.ndarray) -> np.ndarray:
        """LocalBackend.capture_frames, timed."""
        started = time.perf_counter()
        try:
            return self.backend.capture_frames(programs, episode_program, seeds)
        finally:
            self.seconds += time.perf_counter() - started


def bench_generation(scenario: Scenario, repeats: int) -> None:
    """Seconds per generation of the one-dog evolution and the share spent simulating."""
    from evolution.gp.algorithm import Evolution

    generations = 3
    backend = _TimedBackend(scenario)
    evolution = Evolution(scenario, backend)
    state = evolution.start()
    times, engine_shares = [], []
    for _ in range(max(repeats, generations)):
        started, in_engine = time.perf_counter(), backend.seconds
        evolution.advance(state)
        times.append(time.perf_counter() - started)
        engine_shares.append((backend.seconds - in_engine) / times[-1])
    per_generation = statistics.median(times)
    total = per_generation * scenario.gp.generations
    print(
        f"generation: population {scenario.gp.population} x {scenario.episodes} episodes, "
        f"median of {len(times)} generations (1 to {len(times)})"
    )
    print(
        f"  {per_generation:.2f} s per generation -> {total / 60:.1f} min for {scenario.gp.generations} generations; "
        f"{100 * statistics.median(engine_shares):.0f}% of it in the engine, the rest breeding and encoding"
    )


def bench_recording(scenario: Scenario, repeats: int) -> None:
    """Seconds to record 3 episodes (best.rrd) and one generation's evolution.rrd entries."""
    from shepherd_pymunk.pictures.recording import EvolutionRecording, record_episodes

    program = load_controller("simple-dog", scenario)
    result = run_episodes(scenario, program, 3, seed=3, trajectories=True)
    assert result.trajectories is not None
    with tempfile.TemporaryDirectory() as folder:
        best = median_seconds(
            lambda: record_episodes(scenario, result.trajectories, Path(folder) / "best.rrd", title="bench"), repeats
        )
        replay = run_episodes(scenario, program, 1, seed=3, trajectories=True).trajectories
        recording = EvolutionRecording(scenario, Path(folder) / "evolution.rrd")
        stats = {"max": 0.5, "mean": 0.2, "size_mean": 40.0}
        generation = median_seconds(lambda: recording.log_generation(1, stats), repeats)
        replayed = median_seconds(lambda: recording.log_replay(1, str(program.text), replay), repeats)
        recording.close()
    print(f"recording: median of {repeats}")
    print(f"  best.rrd (3 episodes x {scenario.simulation.steps} steps): {best:.3f} s")
    print(
        f"  evolution.rrd: {1000 * generation:.2f} ms per generation's statistics, "
        f"{1000 * replayed:.1f} ms per replayed episode (every {scenario.recording.every} generations)"
    )


def interleaved_rates(runs: dict[str, Callable[[], float]], repeats: int) -> None:
    """Each run's rate (work per second) `repeats` times, the runs taking turns (after one
    warm-up each), so that all of them meet the same load; then a line per run: the median
    and range by wall time, the median per CPU second (which the host's steal does not
    lower), and the median ratios of each later run to the first over the turns. A run
    returns its work per call."""
    for run in runs.values():
        run()
    walls: dict[str, list[float]] = {name: [] for name in runs}
    cpus: dict[str, list[float]] = {name: [] for name in runs}
    for _ in range(repeats):
        for name, run in runs.items():
            wall, cpu = time.perf_counter(), time.process_time()
            work = run()
            walls[name].append(work / (time.perf_counter() - wall))
            cpus[name].append(work / max(time.process_time() - cpu, 1e-9))
    first = next(iter(runs))
    for name in runs:
        ordered = sorted(walls[name])
        line = (
            f"  {name:10s} {statistics.median(ordered):,.0f} ({ordered[0]:,.0f} to {ordered[-1]:,.0f}); "
            f"{statistics.median(cpus[name]):,.0f} per CPU second"
        )
        if name != first:
            ratios = [statistics.median(a / b for a, b in zip(rates[name], rates[first])) for rates in (walls, cpus)]
            line += f"; x{ratios[0]:.3f} of {first} (wall), x{ratios[1]:.3f} (CPU)"
        print(line)


def bench_env(scenario: Scenario, repeats: int) -> None:
    """Steps per second of the environments with the captured and the shaped reward, taking
    turns: one episode (`gymnasium.make`, its wrappers included), and 256 episodes stepped
    by one compiled call (`gymnasium.make_vec`) on 1 thread and all threads."""
    from shepherd_pymunk.learning.registration import make, make_vec

    steps, count, rewards = scenario.simulation.steps, 256, ("captured", "shaped")

    def episodes(env: Any, per_step: int) -> Callable[[], float]:  # a gymnasium Env or VectorEnv
        """A call playing one episode of `env` from seed 3, the dog(s) at rest; it returns the
        steps taken (times `per_step`, the episodes each step advances)."""
        rest = np.zeros(env.action_space.shape)

        def episode() -> float:
            env.reset(seed=3)
            for _ in range(steps):
                env.step(rest)
            return per_step * steps

        return episode

    def one(reward: str) -> Callable[[], float]:
        return episodes(make(scenario=scenario, reward=reward), 1)

    def vector(reward: str) -> Callable[[], float]:
        return episodes(make_vec(count, scenario=scenario, reward=reward), count)

    print(f"env: median (range) of {repeats}, the rewards taking turns; a dog at rest, {steps} steps an episode")
    print("  one environment, steps/s:")
    interleaved_rates({reward: one(reward) for reward in rewards}, repeats)
    threads = numba.config.NUMBA_NUM_THREADS
    for count_threads in sorted({1, threads}):
        numba.set_num_threads(count_threads)
        print(f"  vector, {count} episodes, {count_threads} thread(s), episode-steps/s:")
        interleaved_rates({reward: vector(reward) for reward in rewards}, repeats)
    numba.set_num_threads(threads)


FUTURE = REPOSITORY / "scenarios" / "future"


def interleaved_cpu_ms(runs: dict[str, Callable[[int], object]], episodes: int, repeats: int) -> dict[str, float]:
    """Each run's median CPU ms per episode over `repeats` calls of `run(episodes)`, the runs
    taking turns in every repeat (after a warm-up call of 20 episodes each)."""
    for run in runs.values():
        run(20)  # compiled and warm
    cpus: dict[str, list[float]] = {name: [] for name in runs}
    for _ in range(repeats):
        for name, run in runs.items():
            cpu = time.process_time()
            run(episodes)
            cpus[name].append(1000 * (time.process_time() - cpu) / episodes)
    return {name: statistics.median(values) for name, values in cpus.items()}


def episode_steps(scenario: Scenario, controller: Controller, episodes: int, seed: int) -> int:
    """The steps `episodes` episodes of `controller` run: each to its last capture if it
    pens every sheep, else all of simulation.steps (from a recorded run, not timed)."""
    result = run_episodes(scenario, controller, episodes, seed=seed, trajectories=True)
    assert result.trajectories is not None
    captured_at = result.trajectories.captured_at
    done = (captured_at != NEVER).all(axis=1)
    return int(np.where(done, captured_at.max(axis=1), scenario.simulation.steps).sum())


def bench_worlds(scenario: Scenario, repeats: int) -> None:
    """CPU ms per episode on one thread of the one-dog worlds of scenarios/future/ and of
    the paper's, the worlds taking turns in every repeat (so that a busy spell of a shared
    machine falls on all of them), and each one's ratio to the paper's. rand-dog never
    ends an episode early, so its figure is the world's cost per 500 steps; strombom's
    includes the steps its captures save, so it is also given per 1,000 steps run (an
    episode ends at the step its last sheep is captured)."""
    episodes = 400
    worlds = {"paper": load_scenario(REPOSITORY / "scenarios" / "paper" / "one_dog.yaml")}
    for path in sorted(FUTURE.rglob("*one_dog.yaml")):
        worlds[path.stem] = load_scenario(path)
    threads = numba.config.NUMBA_NUM_THREADS
    numba.set_num_threads(1)
    print(f"worlds: CPU ms per episode, 1 thread, {episodes} episodes a call, median of {repeats}, interleaved")
    for name in ("rand-dog", "strombom"):
        controllers = {world: load_controller(name, s) for world, s in worlds.items()}
        runs = {world: partial(run_episodes, s, controllers[world], seed=3) for world, s in worlds.items()}
        steps_run = {world: episode_steps(s, controllers[world], episodes, 3) for world, s in worlds.items()}
        medians = interleaved_cpu_ms(runs, episodes, repeats)
        paper_per_step = medians["paper"] * episodes / steps_run["paper"]
        for world, ms in medians.items():
            per_step = ms * episodes / steps_run[world]
            print(
                f"  {name:9s} {world:34s} {ms:.3f} ms/episode  x{ms / medians['paper']:.2f}"
                f"   {1000 * per_step:.3f} ms/1000 steps  x{per_step / paper_per_step:.2f}"
            )
    numba.set_num_threads(threads)


#: Two of the posts' diamonds, added to the corridor's two fence segments: ten segments.
TWO_POSTS = (
    [[60.0, 32.0], [63.0, 35.0], [60.0, 38.0], [57.0, 35.0]],
    [[65.0, 57.0], [68.0, 60.0], [65.0, 63.0], [62.0, 60.0]],
)


def ten_segments() -> Scenario:
    """The world of issue 36's cost target: ten fence segments (the corridor's two fences and
    two of the posts' diamonds) with the path and fence features (the corridor's)."""
    corridor = load_scenario(REPOSITORY / "scenarios" / "obstacles" / "corridor_one_dog.yaml")
    return corridor.with_overrides(name="ten_segments", obstacles=[{"points": points} for points in TWO_POSTS])


def bench_obstacles(scenario: Scenario, repeats: int) -> None:
    """CPU ms per episode on one thread of the one-dog worlds of scenarios/obstacles/ against
    the paper's, the worlds taking turns in every repeat, with rand-dog (every episode runs
    its 500 steps, so the figure is the world's cost, features and paths included) and each
    one's ratio to the paper's."""
    episodes = 400
    worlds = {"paper": load_scenario(REPOSITORY / "scenarios" / "paper" / "one_dog.yaml")}
    for path in sorted((REPOSITORY / "scenarios" / "obstacles").glob("*one_dog.yaml")):
        worlds[path.stem] = load_scenario(path)
    worlds["ten_segments"] = ten_segments()
    threads = numba.config.NUMBA_NUM_THREADS
    numba.set_num_threads(1)
    print(f"obstacles: CPU ms per episode, 1 thread, {episodes} episodes a call, median of {repeats}, interleaved")
    runs = {world: partial(run_episodes, s, load_controller("rand-dog", s), seed=3) for world, s in worlds.items()}
    medians = interleaved_cpu_ms(runs, episodes, repeats)
    for world, ms in medians.items():
        rows = np.diff(build_world(worlds[world]).pen_fence_starts).mean()  # over the worlds it draws
        print(f"  rand-dog {world:20s} {rows:5.1f} fence rows {ms:.3f} ms/episode  x{ms / medians['paper']:.2f}")
    numba.set_num_threads(threads)


def bench_sheep(scenario: Scenario, repeats: int) -> None:
    """CPU ms per episode on one thread of the paper's sheep and of a random depth-10 sheep
    program (docs/world.md#sheep-program), taking turns in every repeat, and the ratio.
    rand-dog's episodes all run their 500 steps; simple-dog's end when every sheep is in."""
    from shepherd_pymunk.controllers.kinds import PaperSheep

    episodes = 400
    flocks = {"paper sheep": PaperSheep(), "sheep program": random_deep_tree(scenario, agent="sheep")}
    threads = numba.config.NUMBA_NUM_THREADS
    numba.set_num_threads(1)
    print(f"sheep: CPU ms per episode, 1 thread, {episodes} episodes a call, median of {repeats}, interleaved")
    print(f"  the sheep program: {len(flocks['sheep program'])} nodes")
    for name in ("rand-dog", "simple-dog"):
        dog = load_controller(name, scenario)
        runs = {label: partial(run_episodes, scenario, dog, seed=3, sheep=flock) for label, flock in flocks.items()}
        medians = interleaved_cpu_ms(runs, episodes, repeats)
        for label, ms in medians.items():
            print(f"  {name:10s} {label:14s} {ms:.3f} ms/episode  x{ms / medians['paper sheep']:.2f}")
    numba.set_num_threads(threads)


SECTIONS = {
    "kernel": bench_kernel,
    "pymunk": bench_pymunk,
    "generation": bench_generation,
    "recording": bench_recording,
    "env": bench_env,
    "worlds": bench_worlds,
    "sheep": bench_sheep,
    "obstacles": bench_obstacles,
}


def main() -> None:
    """Run the chosen sections on scenarios/one_dog.yaml."""
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("sections", nargs="*", metavar="SECTION", help=f"any of {', '.join(SECTIONS)} (default: all)")
    parser.add_argument("--repeats", type=int, default=5, help="repeats per figure (median reported)")
    args = parser.parse_args()
    unknown = [name for name in args.sections if name not in SECTIONS]
    if unknown:
        parser.error(f"unknown section {unknown[0]!r}; choose from {', '.join(SECTIONS)}")
    scenario = load_scenario(ONE_DOG)
    print(f"{numba.config.NUMBA_NUM_THREADS} threads available; scenario {ONE_DOG.name}")
    for section in args.sections or SECTIONS:
        SECTIONS[section](scenario, args.repeats)


if __name__ == "__main__":
    main()
