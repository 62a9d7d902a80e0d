"""The generalisation study's tables and figures (evolution/studies/generalisation.py), from
hand-made results: medians and verdicts against each pen's specialist and against Strömbom
at each vision radius; and the refusals of its command line."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from PIL import Image

from evolution.runs.errors import RunError
from evolution.studies import generalisation


def results() -> dict:
    pens = {
        "corner": {"generalist": [0.80, 0.88, 0.90], "specialist": 0.90, "strombom": {"mean": 0.84, "sem": 0.01}},
        "left": {"generalist": [0.50, 0.84, 0.86], "specialist": 0.88, "strombom": {"mean": 0.62, "sem": 0.01}},
    }
    vision = {
        "10": {"generalist": [0.1, 0.3, 0.2], "without_memory": [0.05, 0.15], "strombom": {"mean": 0.25, "sem": 0.01}},
        "whole field": {
            "generalist": [0.9, 0.8, 0.7],
            "without_memory": [0.9, 0.95],
            "strombom": {"mean": 0.8, "sem": 0.01},
        },
    }
    specialists = {"a": {"pen": "corner", "specialist": [0.9, 0.7, 0.8, 0.6]}}
    group = {"label": "one dog", "seeds": [0, 1, 2], "pens": pens, "vision": vision, "specialists": specialists}
    return {"episodes": 100, "groups": {"one_dog": group}}


def with_seeded() -> dict:
    """results() and a generalist started from Strömbom: the same dogs, no specialists."""
    both = results()
    plain = both["groups"]["one_dog"]
    both["groups"]["one_dog_seeded"] = {
        "label": "one dog, started from Strömbom",
        "dogs": "one_dog",
        "seeds": [0, 1],
        "pens": plain["pens"],
        "vision": plain["vision"],
    }
    return both


def test_the_pens_table_says_whether_the_median_is_within_003_of_the_specialist() -> None:
    lines = generalisation.pens_table(results()).splitlines()
    assert lines[2] == "| corner | one dog | 0.880 (0.800-0.900) | 0.900 | yes | 0.840 |"  # 0.02 below
    assert lines[3] == "| left | one dog | 0.840 (0.500-0.860) | 0.880 | no (-0.040) | 0.620 |"


def test_the_vision_table_sets_the_generalist_beside_the_dogs_without_memory_and_strombom() -> None:
    lines = generalisation.vision_table(results()).splitlines()
    assert lines[2] == "| 10 | one dog | 0.200 (0.100-0.300) | 0.100 (0.050-0.150) | 0.250 | no |"
    assert lines[3] == "| whole field | one dog | 0.800 (0.700-0.900) | 0.925 (0.900-0.950) | 0.800 | yes |"


def suite_scores(folder: Path, *means: float) -> None:
    """A suite of worlds a and b, each seed's score in a given, 0.1 in b; Strömbom 0.3."""
    for seed, mean in enumerate(means):
        rows = [
            {
                "world": world,
                "sheep": 20,
                "controller": {"mean": value, "sem": 0.0},
                "strombom": {"mean": 0.3, "sem": 0},
            }
            for world, value in (("a", mean), ("b", 0.1))
        ]
        (folder / f"one_dog-seed-{seed}.json").write_text(json.dumps({"rows": rows}), encoding="utf-8")


def test_the_specialists_table_sets_each_pens_specialists_beside_the_generalists_median(tmp_path: Path) -> None:
    suite_scores(tmp_path, 0.5, 0.2, 0.6)
    lines = generalisation.specialists_table(with_seeded(), tmp_path).splitlines()
    assert lines[2] == "| a | one dog | corner | 0.750 (0.600-0.900) | 0.500 | 0.300 |"
    assert len(lines) == 3  # world b has no specialist; the generalist started from Strömbom has none


def test_the_figures_are_drawn(tmp_path: Path) -> None:
    run = tmp_path / "memory" / "10" / "one_dog" / "seed-0" / "summary.json"  # a dedicated run with memory at R = 10
    run.parent.mkdir(parents=True)
    run.write_text(json.dumps({"best_fitness": {"mean": 0.4}, "baseline": {"mean": 0.3, "beaten": True}}))
    generalisation.draw_vision(with_seeded(), tmp_path / "vision.png", tmp_path / "memory")  # one panel
    suite_scores(tmp_path, 0.5)
    baselines = [
        {"world": "a", "controller": {"mean": 0.2, "sem": 0.0}, "tuned": {"mean": 0.6, "sem": 0.0}},
        {"world": "b", "controller": None, "tuned": {"mean": 0.4, "sem": 0.0}},  # simple-dog skipped there
    ]
    (tmp_path / "one_dog-baselines.json").write_text(json.dumps({"rows": baselines}), encoding="utf-8")
    seeded = tmp_path / "seeded"
    seeded.mkdir()
    suite_scores(seeded, 0.7, 0.9)
    generalisation.draw_suite(tmp_path / "suite.png", tmp_path, seeded)
    for name in ("vision.png", "suite.png"):
        with Image.open(tmp_path / name) as image:
            assert image.mode == "P" and image.width > 500  # the figures are kept in palette mode


@pytest.mark.parametrize(
    ("argv", "message"),
    [
        (["--groups", "two_dogs"], "--groups: two_dogs: not one of one_dog, three_dogs"),
        (["--future", "{tmp}/absent.json"], "--future: {tmp}/absent.json: no such file"),
        (["--out", "{tmp}", "--groups", "one_dog"], "{tmp}/suite: no one_dog-seed-S.json"),
    ],
)
def test_bad_input_is_refused_in_one_line(argv: list[str], message: str, tmp_path: Path) -> None:
    with pytest.raises(RunError) as error:
        generalisation.main([word.format(tmp=tmp_path) for word in argv] + ["--check"])
    assert str(error.value).startswith(message.format(tmp=tmp_path))
