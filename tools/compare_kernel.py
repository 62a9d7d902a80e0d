"""Compare the kernel's CPU time per episode between two versions of the code, interleaved.

On a shared machine one figure moves by 10% from minute to minute; what a change costs shows
only when the two versions run in turns, at the same hour, and their medians are compared:

    python tools/compare_kernel.py --base HEAD~1              # the working tree against HEAD~1
    python tools/compare_kernel.py --base main --rounds 9

Each round runs one process of each version (their order alternating); a process measures
`--episodes` episodes of each configuration on one thread, after a warm-up, in CPU time
(`time.process_time`, which leaves out what the host steals). The base is checked out into a
temporary git worktree. Printed: every round, then each configuration's medians and ranges.
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile
from pathlib import Path

REPOSITORY = Path(__file__).resolve().parent.parent

#: (scenario, controller) pairs measured in each process.
CONFIGURATIONS = (
    ("scenarios/paper/one_dog.yaml", "simple-dog"),
    ("scenarios/paper/one_dog.yaml", "docs/reproduction/one_dog_best.txt"),
    ("scenarios/paper/one_dog.yaml", "strombom"),
    ("scenarios/paper/three_dogs.yaml", "docs/reproduction/three_dogs_best.txt"),
    ("scenarios/obstacles/posts_one_dog.yaml", "docs/results/obstacles/posts_one_dog_best.txt"),
    ("scenarios/obstacles/drawn_three_dogs.yaml", "strombom"),
)

_MEASURE = """
import json, sys, time
import numba
numba.set_num_threads(1)
from shepherd_pymunk import load_controller, load_scenario, run_episodes
episodes, out = int(sys.argv[1]), []
for scenario_path, controller in json.loads(sys.argv[2]):
    scenario = load_scenario(scenario_path)
    program = load_controller(controller, scenario)
    run_episodes(scenario, program, 50, seed=1)
    started = time.process_time()
    run_episodes(scenario, program, episodes, seed=3)
    out.append(1000 * (time.process_time() - started) / episodes)
print(json.dumps(out))
"""


def measure(tree: Path, episodes: int) -> list[float]:
    """ms of CPU per episode of each configuration, in a fresh process running `tree`'s code."""
    environment = dict(os.environ, PYTHONPATH=str(tree))
    output = subprocess.run(
        [sys.executable, "-c", _MEASURE, str(episodes), json.dumps(CONFIGURATIONS)],
        cwd=tree,
        env=environment,
        capture_output=True,
        text=True,
        check=True,
    ).stdout
    return json.loads(output.strip().splitlines()[-1])


def main() -> None:
    """Run the rounds and print the comparison."""
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--base", required=True, help="the git revision to compare the working tree against")
    parser.add_argument("--rounds", type=int, default=7, help="rounds, one process of each version (default 7)")
    parser.add_argument("--episodes", type=int, default=1500, help="episodes per configuration (default 1500)")
    args = parser.parse_args()
    with tempfile.TemporaryDirectory() as folder:
        base = Path(folder) / "base"
        subprocess.run(["git", "worktree", "add", "--detach", str(base), args.base], cwd=REPOSITORY, check=True)
        try:
            trees = {"base": base, "this": REPOSITORY}
            for tree in trees.values():
                measure(tree, 20)  # compile, or fill the cache, outside the rounds
            figures: dict[str, list[list[float]]] = {"base": [], "this": []}
            for round_ in range(args.rounds):
                order = ("base", "this") if round_ % 2 == 0 else ("this", "base")
                for name in order:
                    figures[name].append(measure(trees[name], args.episodes))
                    print(name, " ".join(f"{ms:.4f}" for ms in figures[name][-1]), flush=True)
        finally:
            subprocess.run(["git", "worktree", "remove", "--force", str(base)], cwd=REPOSITORY, check=True)
    print(f"\nms of CPU per episode on one thread, median (range) of {args.rounds} interleaved rounds:")
    for index, (scenario, controller) in enumerate(CONFIGURATIONS):
        base_ms, this_ms = ([row[index] for row in figures[name]] for name in ("base", "this"))
        ratio = statistics.median(this_ms) / statistics.median(base_ms)
        print(
            f"  {Path(scenario).stem} {Path(controller).stem}: base {statistics.median(base_ms):.4f} "
            f"({min(base_ms):.4f}-{max(base_ms):.4f}), this {statistics.median(this_ms):.4f} "
            f"({min(this_ms):.4f}-{max(this_ms):.4f}), x{ratio:.3f}"
        )


if __name__ == "__main__":
    main()
