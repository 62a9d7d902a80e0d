"""The reproduction's report and figures, rebuilt from results.json alone.

REPORT.md: a table per experiment with the paper's value, ours (mean +- SE), the
difference in standard errors, the seed and wall time; the evolved programs; remarks.
Figures: fig1_field.png (a still of the field), fig2_fitness.png (max and mean fitness
per generation of the one-dog run), fig3_controllers.png (every controller's fitness with
error bars), fig4_adaptability.png (simple-dog vs the evolved three-dog controller, and
three strombom dogs where the results hold them).
"""

from __future__ import annotations

import io
import json
import math
from collections.abc import Mapping
from pathlib import Path
from typing import Any

from matplotlib.figure import Figure

from shepherd_pymunk.analysis.simplify import simplify, verify
from shepherd_pymunk.controllers.loading import load_controller, program_from_text
from shepherd_pymunk.engines.simulate import run_episodes
from shepherd_pymunk.outputs.atomic import write_text_atomic
from shepherd_pymunk.pictures.render import render_episode
from shepherd_pymunk.scenario.schema import Scenario

from ..runs.figures import fitness_figure, save_figure
from .experiments import BY_NAME, ONE_DOG_RUN, SWEEP_FOLDER, SWEEPS, of_kind, variant_label

# The controllers' table and Figure 3: baselines and evolutions; Figure 4: the variants.
CONTROLLERS = tuple(experiment.name for experiment in of_kind("baseline", "split", "evolution"))
EVOLVED = tuple(experiment.name for experiment in of_kind("evolution"))
VARIANTS = tuple(of_kind("adaptability"))
# The adaptability study's controllers, as results.json names them (older results lack strombom).
ADAPTABILITY_COLUMNS = ("simple-dog", "three-dog evolved", "three-dog strombom")
FIGURES = ("fig1_field.png", "fig2_fitness.png", "fig3_controllers.png", "fig4_adaptability.png")


def _ok(entry: Mapping[str, Any] | None) -> bool:
    return bool(entry) and entry.get("status") == "ok"


def _fmt(mean: float, sem: float) -> str:
    return f"{mean:.3f} +- {sem:.3f}"


def difference_in_se(ours: Mapping[str, float], paper: tuple[float, float]) -> float:
    """(ours - paper) in units of the combined standard error of the two means."""
    combined = math.hypot(ours["sem"], paper[1])
    return (ours["mean"] - paper[0]) / combined if combined > 0 else math.inf


def write_figures(out: Path, data: Mapping[str, Any], scenario: Scenario) -> None:
    """Draw the four figures from the results (a missing experiment leaves its part out)."""
    experiments = data["experiments"]
    _field_still(out / FIGURES[0], experiments, scenario)
    _fitness_growth(out / FIGURES[1], experiments.get(ONE_DOG_RUN))
    _controllers(out / FIGURES[2], experiments)
    _adaptability(out / FIGURES[3], experiments)


def _field_still(path: Path, experiments: Mapping[str, Any], scenario: Scenario) -> None:
    evolved = experiments.get(ONE_DOG_RUN)
    if _ok(evolved):
        program, label = program_from_text(evolved["program"], scenario), "evolved one-dog controller"
    else:
        program, label = load_controller("simple-dog", scenario), "simple-dog"
    result = run_episodes(scenario, program, 1, seed=0, trajectories=True)
    render_episode(scenario, result.trajectories, path, size=(600, 600), title=label)  # type: ignore[arg-type]


def _fitness_growth(path: Path, entry: Mapping[str, Any] | None) -> None:
    rows = entry["logbook"] if _ok(entry) else []
    save_figure(fitness_figure(rows, "Growth of fitness, one dog (paper's Figure 2)"), path, dpi=100)


def _controllers(path: Path, experiments: Mapping[str, Any]) -> None:
    names = [name for name in CONTROLLERS if _ok(experiments.get(name))]
    figure = Figure(figsize=(9, 4.5))
    axes = figure.add_subplot()
    positions = range(len(names))
    axes.bar(
        [p - 0.2 for p in positions],
        [experiments[n]["mean"] for n in names],
        width=0.4,
        yerr=[experiments[n]["sem"] for n in names],
        capsize=3,
        label="ours",
    )
    with_paper = [(p, paper) for p, n in zip(positions, names) if (paper := BY_NAME[n].paper)]
    axes.bar(
        [p + 0.2 for p, _ in with_paper],
        [v[0] for _, v in with_paper],
        width=0.4,
        yerr=[v[1] for _, v in with_paper],
        capsize=3,
        label="paper",
    )
    _save_bars(path, figure, [name.replace(", ", ",\n") for name in names], "Evaluated fitness (paper's Figure 3)")


def _adaptability(path: Path, experiments: Mapping[str, Any]) -> None:
    variants = [v for v in VARIANTS if _ok(experiments.get(v.name))]
    figure = Figure(figsize=(8, 4))
    axes = figure.add_subplot()
    controllers = [c for c in ADAPTABILITY_COLUMNS if all(c in experiments[v.name] for v in variants)]
    width = 0.8 / max(1, len(controllers))
    for index, controller in enumerate(controllers):
        entries = [experiments[v.name][controller] for v in variants]
        offset = (index - (len(controllers) - 1) / 2) * width
        axes.bar(
            [i + offset for i in range(len(variants))],
            [e["mean"] for e in entries],
            width=width,
            yerr=[e["sem"] for e in entries],
            capsize=3,
            label=controller,
        )
    _save_bars(path, figure, [variant_label(v) for v in variants], "Changed conditions (paper's Figure 4)")


def _save_bars(path: Path, figure: Figure, labels: list[str], title: str) -> None:
    """Label a bar chart of captured fractions (one group of bars per label) and save it."""
    (axes,) = figure.axes
    axes.set_xticks(range(len(labels)), labels, rotation=15)
    axes.set(ylabel="mean captured fraction", ylim=(0, 1), title=title)
    axes.legend()
    figure.tight_layout()
    save_figure(figure, path, dpi=100)


def write_report(out: Path, data: Mapping[str, Any]) -> None:
    """REPORT.md from the results."""
    experiments = data["experiments"]
    text = io.StringIO()
    mode = "quick run (small sizes: not comparable to the paper)" if data.get("quick") else "full run"
    text.write(
        f"# The paper, reproduced\n\n{mode}; seed {data['seed']}; total wall time {data.get('seconds', 0):.0f} s.\n\n"
    )
    text.write("## Controllers (the paper's Figure 3)\n\n")
    text.write("| controller | paper | ours | difference (SE) | episodes | seed | wall time (s) |\n")
    text.write("| --- | --- | --- | --- | --- | --- | --- |\n")
    for name in CONTROLLERS:
        entry = experiments.get(name)
        reported = BY_NAME[name].paper
        paper_text = _fmt(*reported) if reported else BY_NAME[name].compared_with
        if not _ok(entry):
            text.write(f"| {name} | {paper_text} | failed: {_error(entry)} | | | | |\n")
            continue
        difference = f"{difference_in_se(entry, reported):+.1f}" if reported else ""
        text.write(
            f"| {name} | {paper_text} | {_fmt(entry['mean'], entry['sem'])} | {difference} | "
            f"{entry['episodes']} | {entry['seed']} | {entry['seconds']:.1f} |\n"
        )
    _seed_spread(text)
    text.write("\n## Adaptability (the paper's Figure 4)\n\n")
    controller = experiments.get("adaptability/reference", {}).get("controller", "three-dog evolved")
    text.write(
        "The paper shows these as a figure without numbers; simple-dog runs with one dog, the\n"
        f"evolved three-dog controller (`{controller}`) and strombom (not in the paper) with three.\n\n"
    )
    text.write(
        "| condition | simple-dog | evolved three-dog | three strombom dogs | episodes | seed | wall time (s) |\n"
    )
    text.write("| --- | --- | --- | --- | --- | --- | --- |\n")
    for variant in VARIANTS:
        entry = experiments.get(variant.name)
        label = variant_label(variant)
        if not _ok(entry):
            text.write(f"| {label} | failed: {_error(entry)} | | | | | |\n")
            continue
        simple = entry["simple-dog"]
        cells = " | ".join(
            _fmt(entry[c]["mean"], entry[c]["sem"]) if c in entry else "not run" for c in ADAPTABILITY_COLUMNS
        )
        text.write(f"| {label} | {cells} | {simple['episodes']} | {entry['seed']} | {entry['seconds']:.1f} |\n")
    text.write("\n## Evolved programs\n\n")
    for name in ("split-dog", *EVOLVED):
        entry = experiments.get(name)
        if _ok(entry):
            recording = (
                f" Recording: `{entry['recording']}` (`rerun {entry['recording']}`)." if entry.get("recording") else ""
            )
            text.write(
                f"**{name}** ({entry.get('generations', '?')} generations).{recording}\n\n"
                f"```\n{entry['program']}\n```\n\n"
            )
            text.write(_simplified(entry["program"], BY_NAME[name].load(), entry["episodes"], entry["seed"]))
    text.write("## Remarks\n\n")
    for remark in _remarks(experiments, bool(data.get("quick"))):
        text.write(f"- {remark}\n")
    text.write("\n## Figures\n\n")
    for figure in FIGURES:
        text.write(f"![{figure}]({figure})\n\n")
    write_text_atomic(out / "REPORT.md", text.getvalue())


def _simplified(program: str, scenario: Scenario, episodes: int, seed: int) -> str:
    """The program simplified exactly, its sizes, and both run on `episodes` episodes."""
    simplified = simplify(program, scenario)
    check = verify(scenario, simplified.original, simplified.text, episodes, seed)
    return (
        f"Simplified exactly: {simplified.size_before} nodes to {simplified.size_after}; the two programs on "
        f"the same episodes: {check.describe()}.\n\n```\n{simplified.text}\n```\n\n"
    )


def _seed_spread(text: io.StringIO) -> None:
    """The seed-spread table of the committed sweeps (experiments.SWEEPS), those that exist."""
    rows = []
    for label, folder in SWEEPS:
        path = SWEEP_FOLDER / folder / "sweep.json"
        if path.is_file():
            summary = json.loads(path.read_text(encoding="utf-8"))["summary"]
            seeds = summary["seeds"]
            rows.append(
                f"| {label} | {seeds[0]}-{seeds[-1]} | {summary['median']:.3f} | {summary['minimum']:.3f} | "
                f"{summary['maximum']:.3f} | {summary['beat_simple_dog']}/{len(seeds)} | "
                f"{summary['beat_paper']}/{len(seeds)} (paper {summary['paper']:.3f}) | "
                f"`docs/sweeps/{folder}` |"
            )
    if not rows:
        return
    text.write(
        "\n## Seeds (the committed sweeps, `python -m evolution.sweep`)\n\n"
        "Each seed's best re-measured on 10,000 fresh episodes; one run above is one of these seeds.\n\n"
        "| search | seeds | median | minimum | maximum | beat simple-dog | reach the paper | outputs |\n"
        "| --- | --- | --- | --- | --- | --- | --- | --- |\n"
    )
    text.write("".join(f"{row}\n" for row in rows))


def _error(entry: Mapping[str, Any] | None) -> str:
    return "not run" if not entry else str(entry.get("error", "unknown error")).replace("|", "/")


def _remarks(experiments: Mapping[str, Any], quick: bool) -> list[str]:
    """Short honest remarks on where ours differs from the paper."""
    if quick:
        return ["A quick run uses tiny populations and few episodes: it checks the pipeline, not the paper."]
    remarks = []
    for experiment in of_kind("baseline", "evolution"):
        name, reported, entry = experiment.name, experiment.paper, experiments.get(experiment.name)
        if not _ok(entry) or reported is None:
            continue
        difference = difference_in_se(entry, reported)
        if abs(difference) <= 3:
            remarks.append(f"{name}: within 3 standard errors of the paper ({difference:+.1f}).")
        elif name in EVOLVED:
            better = "above" if difference > 0 else "below"
            remarks.append(
                f"{name}: {better} the paper by {entry['mean'] - reported[0]:+.3f}. An evolved result "
                "depends on the seed and on one run; the paper reports one run too."
            )
        else:
            remarks.append(f"{name}: differs from the paper by {difference:+.1f} standard errors.")
    split, rand = experiments.get("split-dog"), experiments.get("rand-dog")
    if _ok(split) and _ok(rand):
        relation = "below" if split["mean"] < rand["mean"] else "above"
        remarks.append(
            f"split-dog is {relation} rand-dog here ({split['mean']:.3f} vs {rand['mean']:.3f}); "
            "the paper found it below."
        )
    return remarks
