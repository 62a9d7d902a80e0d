"""`python -m evolution.explain`: an evolved program made readable, and checked.

    python -m evolution.explain scenarios/one_dog.yaml --controller runs/.../best.txt

Simplifies the program exactly (shepherd_pymunk.analysis.simplify), checks the simplified program
against the original on the same episodes (10,000 by default), prints both sizes, the
verdict and a readable form (nested `if a <= b:` blocks, the force as arithmetic,
constants rounded for reading), and writes into --out (default `explain-<program stem>/`):
`simplified.txt` (the exact simplified program), `explain.md` (all of the above), and the
pictures `policy.png` (the dog's force over its position, coloured by case) and
`behaviour.png` (where the dogs spend their time, and the flock's centre of mass).
Exit status 0 if the check passed, 1 if it did not.

With `--sheep SHEEP.txt` (a sheep program, docs/world.md#sheep-program) it explains the sheep
program instead, checked on episodes against the `--controller` dog, and writes
`simplified.txt` and `explain.md` (no pictures: they draw a dog's policy):

    python -m evolution.explain scenarios/one_dog.yaml --controller best_dog.txt --sheep best_sheep.txt
"""

from __future__ import annotations

import argparse
from collections.abc import Sequence
from pathlib import Path

from shepherd_pymunk.analysis.expression import Forest
from shepherd_pymunk.analysis.pruning import Pruned, prune
from shepherd_pymunk.analysis.readable import decision_tree, render
from shepherd_pymunk.analysis.simplify import Simplified, Verification, simplify, verify
from shepherd_pymunk.controllers.kinds import KIND_NAMES
from shepherd_pymunk.controllers.loading import program_from_text
from shepherd_pymunk.controllers.program import Program, SheepProgram
from shepherd_pymunk.engines.simulate import run_episodes
from shepherd_pymunk.outputs.atomic import check_writable, prepare_folder, write_text_atomic
from shepherd_pymunk.pictures.policy import BEHAVIOUR_EPISODES, draw_program

from .cli import (
    ControllerRequest,
    UserError,
    add_controller_arguments,
    add_episodes_argument,
    checked_episodes,
    run_command,
)
from .gp.streams import PRUNING_STREAM

VERIFY_EPISODES = 10_000
PRUNE_EPISODES = 10_000
NOTES = (
    "Constants are rounded for reading; simplified.txt holds the exact program. "
    "`/` is protected division (x / 0 is 1); `a <= b` is false when either side is NaN; "
    "a non-finite force component counts as 0."
)


def build_parser() -> argparse.ArgumentParser:
    """The command line of `python -m evolution.explain`."""
    parser = argparse.ArgumentParser(
        prog="python -m evolution.explain",
        description="Simplify a program exactly, check it on episodes, and write a readable form and pictures; "
        "with --sheep PROGRAM, the sheep program instead, checked against the --controller dog (no pictures).",
    )
    add_controller_arguments(parser)
    add_episodes_argument(
        parser,
        VERIFY_EPISODES,
        f"episodes of the check (default {VERIFY_EPISODES:,}); the "
        f"behaviour picture records the first {BEHAVIOUR_EPISODES} of them",
    )
    parser.add_argument("--out", metavar="DIR", help="where to write (default: explain-<program stem>/)")
    parser.add_argument(
        "--prune",
        type=float,
        metavar="SHARE",
        help="also write pruned.txt: another program, without the qif sides the original takes on fewer than "
        f"SHARE of the steps of {BEHAVIOUR_EPISODES} episodes (e.g. 0.01), simplified again, and both measured "
        f"on {PRUNE_EPISODES:,} fresh episodes",
    )
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Explain the program; 0 if the simplified program verified, 1 if not."""
    args = build_parser().parse_args(argv)
    checked_episodes(args.episodes)
    if args.prune is not None and not 0.0 < args.prune < 1.0:
        raise UserError(f"--prune: must be a share of the steps, above 0 and below 1 (got {args.prune})")
    request = ControllerRequest.from_arguments(args)
    if isinstance(request.sheep, SheepProgram):
        if args.prune is not None:
            raise UserError("--prune: prunes a dog's program; a sheep program is explained without it")
        out = check_writable(Path(args.out or f"explain-{Path(args.sheep).stem}"), folder=True)
        return explain_sheep(request, request.sheep, args.episodes, out)
    out = check_writable(Path(args.out or f"explain-{Path(args.controller).stem}"), folder=True)
    scenario = request.scenario
    too_many = scenario.too_many_values(min(BEHAVIOUR_EPISODES, args.episodes), recorded=True)
    if too_many:  # the pictures and the pruning record these episodes whole
        raise UserError(f"--episodes: the pictures' {too_many}")
    if not isinstance(request.program, Program):
        kind = KIND_NAMES[request.program.kind]
        raise UserError(f"{request.name}: a {kind} controller, not a program tree: nothing to explain")
    result = simplify(request.program.text, scenario)
    check = verify(
        scenario,
        result.original,
        result.text,
        episodes=args.episodes,
        seed=request.seed,
        engine=request.engine,
        opponent=request.sheep,
    )
    forest = Forest()
    tree = decision_tree(forest.parse(result.text, scenario), forest, scenario)
    readable = "\n".join(render(tree))
    print_summary(f"{request.name} on {scenario.name}", result, check, readable)
    name = f"{Path(request.name).stem} on {scenario.name}"
    draw_program(
        scenario,
        program_from_text(result.text, scenario),
        tree,
        prepare_folder(out),
        name,
        episodes=min(BEHAVIOUR_EPISODES, args.episodes),
        seed=request.seed,
        engine=request.engine,
        sheep=request.sheep,
    )
    write_text_atomic(out / "simplified.txt", result.text + "\n")
    written = ["simplified.txt", "explain.md", "policy.png", "behaviour.png"]
    markdown = explanation(name, result, check, readable)
    if args.prune is not None:
        pruned, comparison = pruned_comparison(request, result, args.prune)
        print("", comparison.strip(), sep="\n")
        write_text_atomic(out / "pruned.txt", pruned.text + "\n")
        markdown += "\n" + comparison
        written.insert(1, "pruned.txt")
    write_text_atomic(out / "explain.md", markdown)
    print(f"\nwrote {out}/: {', '.join(written)}")
    return 0 if check.identical else 1


def print_summary(name: str, result: Simplified, check: Verification, readable: str) -> None:
    """Print the sizes, the simplified program, the verdict, the terminals read and the readable form."""
    print(
        f"{name}: {result.size_before} nodes -> {result.size_after} nodes",
        f"simplified: {result.text}",
        f"verification: {check.describe()}",
        f"reads: {', '.join(result.features_read) or '(nothing)'}; "
        f"never reads: {', '.join(result.features_unread) or '(nothing)'}",
        "",
        readable,
        sep="\n",
    )


def explain_sheep(request: ControllerRequest, sheep: SheepProgram, episodes: int, out: Path) -> int:
    """Explain the sheep program `sheep`, checked against the request's dog: print the sizes,
    the verdict and the readable form, and write simplified.txt and explain.md into `out`;
    0 if the check passed, 1 if not."""
    scenario = request.scenario
    result = simplify(sheep.text, scenario, "sheep")
    check = verify(
        scenario,
        result.original,
        result.text,
        episodes=episodes,
        seed=request.seed,
        engine=request.engine,
        agent="sheep",
        opponent=request.program,
    )
    forest = Forest()
    readable = "\n".join(render(decision_tree(forest.parse(result.text, scenario, "sheep"), forest, scenario, "sheep")))
    name = f"sheep {request.sheep_name} against {request.name}"
    print_summary(f"{name} on {scenario.name}", result, check, readable)
    folder = prepare_folder(out)
    write_text_atomic(folder / "simplified.txt", result.text + "\n")
    write_text_atomic(folder / "explain.md", explanation(f"{name} on {scenario.name}", result, check, readable, False))
    print(f"\nwrote {out}/: simplified.txt, explain.md")
    return 0 if check.identical else 1


def pruned_comparison(request: ControllerRequest, result: Simplified, share: float) -> tuple[Pruned, str]:
    """Prune the simplified program on the episodes it plays and measure both on fresh
    episodes: the pruned program, and the Markdown section of explain.md that says so."""
    scenario = request.scenario
    watched = run_episodes(
        scenario,
        program_from_text(result.text, scenario),
        BEHAVIOUR_EPISODES,
        seed=request.seed,
        engine=request.engine,
        trajectories=True,
        sheep=request.sheep,
    ).trajectories
    assert watched is not None
    pruned = prune(result.text, scenario, watched, share)
    rows = []
    for label, text, size in (("original", result.text, result.size_after), ("pruned", pruned.text, pruned.size)):
        measured = run_episodes(
            scenario,
            program_from_text(text, scenario),
            PRUNE_EPISODES,
            seed=request.seed,
            stream=PRUNING_STREAM,
            sheep=request.sheep,
        )
        rows.append(f"| {label} | {size} | {measured.mean:.4f} +- {measured.sem:.4f} |")
    return pruned, "\n".join(
        [
            "## Pruned: another program",
            "",
            f"Not the original: the simplified program without the qif sides it takes on fewer than {share:g} of "
            f"the steps of {BEHAVIOUR_EPISODES} episodes, simplified again. Its force differs from the "
            f"original's on {pruned.differs:.2%} of those steps. Both measured on {PRUNE_EPISODES:,} fresh "
            "episodes (captured fraction, mean +- SE):",
            "",
            "| program | nodes | captured |",
            "| --- | --- | --- |",
            *rows,
            "",
            "```",
            pruned.text,
            "```",
            "",
        ]
    )


def explanation(name: str, result: Simplified, check: Verification, readable: str, pictures: bool = True) -> str:
    """The Markdown of `explain.md` (without its pictures' section unless `pictures`)."""
    never = ", ".join(f"`{n}`" for n in result.features_unread) or "none: every feature matters"
    return "\n".join(
        [
            f"# {name}",
            "",
            f"Simplified exactly from {result.size_before} to {result.size_after} nodes: the same force, bit for "
            "bit, for every input the world can produce (docs/world.md#feature-ranges).",
            "",
            f"Verification: {check.describe()}. Both programs ran the same episodes; captures and every "
            "position and velocity at every step were compared bit for bit.",
            "",
            f"Features read: {', '.join(f'`{n}`' for n in result.features_read) or 'none'}. Never read: {never}.",
            "",
            "## Readable form",
            "",
            "```python",
            readable,
            "```",
            "",
            NOTES,
            "",
            "## Simplified program (exact)",
            "",
            "```",
            result.text,
            "```",
            "",
            *(PICTURES if pictures else ()),
        ]
    )


PICTURES = (
    "## Pictures",
    "",
    "![policy](policy.png)",
    "",
    "`policy.png`: the dog's force direction at each of its positions, for four positions of the nearest "
    "sheep (white; the only sheep, so also the centre of mass), other dogs (if any) where they are on average; "
    "colours are the cases above, dots a zero force.",
    "",
    "![behaviour](behaviour.png)",
    "",
    "`behaviour.png`: where the dogs spend their time over the recorded episodes (square-root colour scale), "
    "and the free flock's centre of mass in the first few (cyan, a dot at the start).",
    "",
)


if __name__ == "__main__":
    run_command(main)
