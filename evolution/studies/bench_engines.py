"""docs/results/performance.md's table of the engines' benchmarks, from the committed output of
`python tools/bench.py kernel pymunk generation recording env` (docs/results/data/bench/engines-*.txt,
one file a run), the paper's one-dog sweep and the reproduction's results.json.

Each figure is the benchmark's median of its repeats; a cell gives the range over the
committed runs where they differ.
"""

from __future__ import annotations

import re
from collections import defaultdict
from collections.abc import Sequence

from .bench_tables import BENCH, span
from .sweep_table import REPOSITORY, MissingData, read_json, runs, seconds

REPRODUCTION = REPOSITORY / "docs" / "reproduction" / "results.json"
QUICK = REPOSITORY / "docs" / "results" / "data" / "paper_quick.json"
PAPER_SWEEP = "paper_one_dog"
NUMBER = r"[\d.,]+"
#: Each figure's line: a pattern whose named groups are the figures, and the section it is in
#: (the last section header seen) names them.
LINES = (
    re.compile(
        rf"^\s+(?P<program>simple-dog|random depth-10)\s+(?P<wall_1>{NUMBER}) \((?P<cpu_1>{NUMBER})\) ms/episode on 1 "
        rf"thread, (?P<wall_n>{NUMBER}) \((?P<cpu_n>{NUMBER})\) ms/episode on (?P<threads>\d+) threads"
    ),
    re.compile(rf"^\s+(?P<program>simple-dog|random depth-10)\s+(?P<ms>{NUMBER}) ms/episode \(x(?P<times>{NUMBER}) "),
    re.compile(rf"^\s+(?P<seconds>{NUMBER}) s per generation .*; (?P<engine>\d+)% of it in the engine"),
    re.compile(rf"^\s+best\.rrd \(.*\): (?P<best>{NUMBER}) s$"),
    re.compile(
        rf"^\s+evolution\.rrd: (?P<statistics>{NUMBER}) ms per generation's statistics, (?P<replay>{NUMBER}) ms per "
        rf"replayed episode \(every (?P<every>\d+) generations\)"
    ),
    re.compile(
        rf"^\s+(?P<reward>captured|shaped)\s+(?P<wall>{NUMBER}) \({NUMBER} to {NUMBER}\); (?P<cpu>{NUMBER}) per CPU "
        rf"second(; x(?P<wall_ratio>{NUMBER}) of captured \(wall\), x(?P<cpu_ratio>{NUMBER}) \(CPU\))?"
    ),
)
#: Section headers: a line's start -> the section's name (the vector's takes its thread count).
SECTIONS = {
    "kernel engine:": "kernel",
    "pymunk engine:": "pymunk",
    "generation:": "generation",
    "recording:": "recording",
    "  one environment": "env",
}
VECTOR = re.compile(r"^\s+vector, \d+ episodes, (?P<threads>\d+) thread")

Figures = dict[tuple[str, ...], list[float]]


def parse(outputs: Sequence[str]) -> Figures:
    """(section, row, figure) -> one value a run, over the runs' outputs."""
    figures: Figures = defaultdict(list)
    for output in outputs:
        section = ""
        for line in output.splitlines():
            section = next((name for start, name in SECTIONS.items() if line.startswith(start)), section)
            if vector := VECTOR.match(line):
                section = f"vector {vector['threads']}"
            for pattern in LINES:
                if match := pattern.match(line):
                    row = match.groupdict().get("program") or match.groupdict().get("reward") or ""
                    for name, text in match.groupdict().items():
                        if text is not None and name not in ("program", "reward"):
                            figures[section, row, name].append(float(text.replace(",", "")))
                    break
    return figures


def _outputs() -> list[str]:
    files = sorted(BENCH.glob("engines-*.txt"))
    if not files:
        raise MissingData(f"{BENCH.relative_to(REPOSITORY)}: no engines benchmark output")
    return [path.read_text(encoding="utf-8") for path in files]


def _rate(values: Sequence[float], scale: float = 1.0, digits: int = 0) -> str:
    """A rate's range over the runs, with thousands separators: `74,000-91,000`."""
    low, high = (f"{value / scale:,.{digits}f}" for value in (min(values), max(values)))
    return low if low == high else f"{low}-{high}"


def engines_table() -> str:
    """The benchmarks' table: the engines, a generation, a run, the reproduction, a recording
    and the environments."""
    f = parse(_outputs())
    threads = int(f["kernel", "simple-dog", "threads"][0])

    def kernel(program: str) -> str:
        wall_n, cpu_n, wall_1, cpu_1 = (
            span(f["kernel", program, key], 3) for key in ("wall_n", "cpu_n", "wall_1", "cpu_1")
        )
        return f"{wall_n} ms per episode on {threads} threads ({cpu_n} CPU per thread), {wall_1} on 1 ({cpu_1} CPU)"

    paper = runs(PAPER_SWEEP)
    first = min(paper)  # the sweep's first run also compiled the engine
    later = [run for seed, run in paper.items() if seed != first]
    walls, cpus = [run["wall_seconds"] for run in later], [run["cpu_seconds"] for run in paper.values()]
    later_seeds = f"{min(run['seed'] for run in later)}-{max(run['seed'] for run in later)}"
    reproduction, quick = read_json(REPRODUCTION), read_json(QUICK)
    generation = f["generation", "", "seconds"]
    every = f["recording", "", "every"][0]
    per_generation = [s + r / every for s, r in zip(f["recording", "", "statistics"], f["recording", "", "replay"])]
    share = 100 * max(per_generation) / 1000 / min(generation)

    def env(section: str, unit: str, scale: float = 1.0, digits: int = 0) -> str:
        wall, cpu = (_rate(f[section, "captured", key], scale, digits) for key in ("wall", "cpu"))
        return f"{wall} {unit} per second by wall time, {cpu} per CPU second"

    def ratio(section: str) -> str:
        cpu, wall = (span(f[section, "shaped", key], 2) for key in ("cpu_ratio", "wall_ratio"))
        return f"x{cpu} per CPU second, x{wall} by wall time"

    rows = [
        ("kernel, simple-dog, 20 sheep, 1 dog, 500 steps", kernel("simple-dog")),
        ("kernel, random depth-10 tree", kernel("random depth-10")),
        (
            "pymunk engine, simple-dog",
            f"{span(f['pymunk', 'simple-dog', 'ms'], 2)} ms per episode "
            f"(x{span(f['pymunk', 'simple-dog', 'times'], 0)} the kernel on one thread)",
        ),
        (
            "one evolution generation of `scenarios/one_dog.yaml` (`bench.py generation`, generations 1-5)",
            f"{span(generation, 2)} s ({span(f['generation', '', 'engine'], 0)}% of it in the engine)",
        ),
        (
            f"full one-dog run, 250 x 220 x 10, the paper's configuration (`docs/sweeps/{PAPER_SWEEP}/`, 2026-12-15)",
            f"{seconds(min(walls))}-{seconds(max(walls))} s wall for seeds {later_seeds} (seed {first}, the "
            f"sweep's first, {seconds(paper[first]['wall_seconds'])} s), {seconds(min(cpus))}-{seconds(max(cpus))} "
            "s of CPU",
        ),
        (
            "full reproduction, `python -m evolution.paper`",
            f"{seconds(reproduction['seconds'])} s, built in parts, partly on a heavily loaded machine "
            f"(finished {reproduction['finished'][:10]})",
        ),
        (
            "`python -m evolution.paper --quick`",
            f"{seconds(quick['wall_seconds'])} s wall, {seconds(quick['cpu_seconds'])} s CPU, at load average "
            f"{quick['load_average'][0]:.0f}-{quick['load_average'][1]:.0f} ({quick['started'][:10]})",
        ),
        (
            "recording best.rrd (3 episodes x 500 steps)",
            f"{span(f['recording', '', 'best'], 3)} s; evolution.rrd {share:.2f}% of a generation at most",
        ),
        (
            "Gymnasium environment, one episode (`bench.py env`: `gymnasium.make`, its wrappers included, "
            "a dog at rest)",
            env("env", "steps"),
        ),
        (
            "vector environment, 256 episodes a step (`make_vec`, one compiled call a step)",
            f"on 1 thread {env('vector 1', 'million episode-steps', 1e6, 2)}; "
            f"on {threads} threads {env(f'vector {threads}', 'million episode-steps', 1e6, 2)}",
        ),
        (
            "shaped reward against captured (`bench.py env`, the two taking turns, median ratio of the pairs)",
            f"one environment {ratio('env')}; vector {ratio('vector 1')} on 1 thread, "
            f"{ratio(f'vector {threads}')} on {threads}",
        ),
    ]
    lines = ["| what | figure |", "| --- | --- |", *(f"| {what} | {figure} |" for what, figure in rows)]
    return "\n".join(lines) + "\n"
