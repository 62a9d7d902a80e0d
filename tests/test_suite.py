"""The suite command (`python -m evolution.evaluate --suite DIR`): every world scored the way
`evaluate` scores it alone, Strömbom beside it on the same episodes, worlds a controller
cannot run skipped with the reason, the json and csv it writes, and every bad input in one
line with exit status 2."""

from __future__ import annotations

import csv
import json
from pathlib import Path

import pytest
from helpers import write_scenario
from test_inputs import command_status

from evolution import evaluate
from evolution.studies import suite_cache, tune_strombom
from evolution.studies.suite import suite_worlds
from shepherd_pymunk.controllers.loading import load_controller
from shepherd_pymunk.engines.simulate import run_episodes
from shepherd_pymunk.scenario.loading import load_scenario

REPOSITORY = Path(__file__).resolve().parents[1]
SMALL = {"simulation": {"steps": 80}, "sheep": {"count": 6}}
EPISODES = 12


@pytest.fixture
def small_suite(tmp_path: Path) -> Path:
    """Two fixed-pen worlds (one in a subfolder) and one with pens drawn per episode."""
    folder = tmp_path / "suite"
    (folder / "moved").mkdir(parents=True)
    write_scenario(folder, {"name": "corner", **SMALL})
    write_scenario(folder / "moved", {"name": "left", **SMALL, "pen": {"x": 0.0, "y": 37.5, "entrance": "right"}})
    placements = [{"x": 0.0, "y": 0.0}, {"x": 75.0, "y": 75.0, "entrance": "top"}]
    write_scenario(folder, {"name": "drawn", **SMALL, "pen": {"placements": placements}})
    return folder


def suite_run(folder: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str], *extra: str) -> dict:
    out = tmp_path / "scores.json"
    argv = ["--suite", str(folder), "--controller", "simple-dog", "--episodes", str(EPISODES), "--out", str(out)]
    assert evaluate.main([*argv, *extra]) == 0
    capsys.readouterr()
    return json.loads(out.read_text(encoding="utf-8"))


def test_each_world_scores_what_evaluate_gives_it_alone_with_strombom_on_the_same_episodes(
    small_suite: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    data = suite_run(small_suite, tmp_path, capsys, "--seed", "5")
    rows = {row["world"]: row for row in data["rows"]}
    assert list(rows) == ["corner", "drawn", "moved/left"]
    for world, path in (("corner", small_suite / "corner.yaml"), ("moved/left", small_suite / "moved" / "left.yaml")):
        scenario = load_scenario(path)
        for spec, key in (("simple-dog", "controller"), ("strombom", "strombom")):
            alone = run_episodes(scenario, load_controller(spec, scenario), EPISODES, seed=5)
            assert rows[world][key] == {"mean": alone.mean, "sem": alone.sem}


def test_a_second_run_reads_the_built_ins_scores_from_the_cache_and_they_are_what_a_fresh_run_measures(
    small_suite: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    first = suite_run(small_suite, tmp_path, capsys, "--seed", "3")
    again = suite_run(small_suite, tmp_path, capsys, "--seed", "3")
    fresh = suite_run(small_suite, tmp_path, capsys, "--seed", "3", "--no-cache")
    for run, cached in ((first, []), (again, ["controller", "strombom"]), (fresh, [])):
        ran = [row for row in run["rows"] if row["skipped"] is None]
        assert [row["cached"] for row in ran] == [cached] * len(ran)
    assert [row["cached"] for row in again["rows"] if row["skipped"]] == [[]]  # simple-dog cannot run there
    for who in ("controller", "strombom"):
        assert [row[who] for row in again["rows"]] == [row[who] for row in first["rows"]]
        assert [row[who] for row in fresh["rows"]] == [row[who] for row in first["rows"]]


def test_a_changed_world_seed_or_episode_count_is_measured_again(
    small_suite: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    suite_run(small_suite, tmp_path, capsys)
    write_scenario(small_suite, {"name": "corner", **SMALL, "forces": {"F_d": 4.0}})
    rows = {row["world"]: row["cached"] for row in suite_run(small_suite, tmp_path, capsys)["rows"]}
    assert rows == {"corner": [], "drawn": [], "moved/left": ["controller", "strombom"]}
    other_seed = suite_run(small_suite, tmp_path, capsys, "--seed", "9")
    assert all(row["cached"] == [] for row in other_seed["rows"])
    out = tmp_path / "fewer.json"
    argv = ["--suite", str(small_suite), "--controller", "strombom", "--episodes", "5", "--out", str(out)]
    assert evaluate.main(argv) == 0
    rows = json.loads(out.read_text(encoding="utf-8"))["rows"]
    assert all(row["cached"] == ["strombom"] for row in rows)  # measured at 5 episodes once, as the controller
    assert all(row["controller"] == row["strombom"] for row in rows)


def test_a_program_is_always_measured_and_an_unreadable_kept_score_is_measured_again(
    small_suite: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    program = tmp_path / "chase.txt"
    program.write_text("pair(sub(nfs_x, dog_x), sub(nfs_y, dog_y))\n", encoding="utf-8")
    out = tmp_path / "program.json"
    argv = ["--suite", str(small_suite), "--controller", str(program), "--episodes", "4", "--out", str(out)]
    assert evaluate.main(argv) == 0
    for kept in suite_cache.FOLDER.glob("*.json"):
        kept.write_text("{not json", encoding="utf-8")
    assert evaluate.main(argv) == 0
    rows = json.loads(out.read_text(encoding="utf-8"))["rows"]
    assert all(row["skipped"] is None for row in rows)
    assert all(row["cached"] == [] for row in rows)  # the program always, Strömbom's broken files
    assert evaluate.main(argv) == 0
    assert "read from" in capsys.readouterr().out
    assert all(row["cached"] == ["strombom"] for row in json.loads(out.read_text(encoding="utf-8"))["rows"])


def test_a_world_the_controller_cannot_run_is_skipped_with_the_reason_and_left_out_of_the_mean(
    small_suite: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    data = suite_run(small_suite, tmp_path, capsys)
    drawn = next(row for row in data["rows"] if row["world"] == "drawn")
    assert drawn["controller"] is None and "placements" in drawn["skipped"]
    ran = [row for row in data["rows"] if row["skipped"] is None]
    means = [row["controller"]["mean"] for row in ran]
    strombom = [row["strombom"]["mean"] for row in ran]
    overall = data["overall"]
    assert (overall["worlds"], overall["ran"]) == (3, 2)
    assert overall["controller"]["mean"] == pytest.approx(sum(means) / 2)
    assert overall["controller"]["worst"] == min(means)
    assert overall["strombom"]["worst"] == min(strombom)
    assert overall["controller"]["worst_world"] == ran[means.index(min(means))]["world"]


def test_the_csv_holds_the_json_rows_and_the_printed_table_every_world(
    small_suite: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    out = tmp_path / "scores.json"
    argv = ["--suite", str(small_suite), "--controller", "simple-dog", "--episodes", str(EPISODES), "--out", str(out)]
    assert evaluate.main(argv) == 0
    printed = capsys.readouterr().out
    data = json.loads(out.read_text(encoding="utf-8"))
    with out.with_suffix(".csv").open(encoding="utf-8") as handle:
        rows = list(csv.DictReader(handle))
    assert [row["world"] for row in rows] == [row["world"] for row in data["rows"]]
    for row, kept in zip(rows, data["rows"]):
        if kept["controller"] is None:
            assert row["mean"] == "" and row["skipped"] == kept["skipped"]
        else:
            assert float(row["mean"]) == kept["controller"]["mean"]
            assert float(row["strombom_mean"]) == kept["strombom"]["mean"]
    for world in ("corner", "drawn", "moved/left", "mean over 2 of 3 worlds", "worst"):
        assert f"| {world} |" in printed


def test_a_view_gives_the_program_the_features_it_was_evolved_with(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """A program reading the pen group: refused in a suite whose dogs do not read it (it runs
    in none of its worlds), scored there with --view of a scenario whose dogs do."""
    folder = tmp_path / "suite"
    folder.mkdir()
    write_scenario(folder, {"name": "plain", **SMALL})
    program = tmp_path / "pen_reader.txt"
    program.write_text("pair(sub(pen_x, dog_x), sub(pen_y, dog_y))\n", encoding="utf-8")
    view = write_scenario(tmp_path, {"name": "view", "features": ["position", "pen"]})
    out = tmp_path / "scores.json"
    argv = ["--suite", str(folder), "--controller", str(program), "--episodes", "4", "--out", str(out)]
    status, error = command_status(evaluate.main, argv, capsys)
    assert status == 2 and "runs in none of the 1 worlds" in error and "pen_x" in error and "--view" in error
    assert not out.exists()
    assert evaluate.main([*argv, "--view", str(view)]) == 0
    assert json.loads(out.read_text(encoding="utf-8"))["rows"][0]["controller"] is not None
    capsys.readouterr()


def test_a_view_gives_the_strombom_group_the_parameters_it_was_evolved_with(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """A program steering at the strombom group's target, viewed as a scenario whose
    `strombom:` section moves that target, scores what it scores in the world with that
    section: the world's own Strömbom beside it stays the one rule."""
    folder = tmp_path / "suite"
    folder.mkdir()
    world = write_scenario(folder, {"name": "plain", "simulation": {"steps": 1500}, "sheep": {"count": 10}})
    program = tmp_path / "strombom_reader.txt"
    program.write_text("pair(mul(sub(stb_x, dog_x), 0.05), mul(sub(stb_y, dog_y), 0.05))\n", encoding="utf-8")
    moved = {"cohesion": 2.5, "drive_distance": 0.6}
    features = ["position", "strombom"]
    view = write_scenario(tmp_path, {"name": "view", "features": features, "strombom": moved})
    out = tmp_path / "scores.json"
    argv = ["--suite", str(folder), "--controller", str(program), "--episodes", str(EPISODES), "--out", str(out)]
    assert evaluate.main([*argv, "--view", str(view)]) == 0
    row = json.loads(out.read_text(encoding="utf-8"))["rows"][0]
    seen = load_scenario(world).with_overrides(features=features, **{f"strombom.{k}": v for k, v in moved.items()})
    unmoved = load_scenario(world).with_overrides(features=features)
    alone = {
        name: run_episodes(scenario, load_controller(str(program), scenario), EPISODES)
        for name, scenario in (("seen", seen), ("unmoved", unmoved))
    }
    assert alone["seen"].mean != alone["unmoved"].mean  # the section moves the target here
    assert row["controller"] == {"mean": alone["seen"].mean, "sem": alone["seen"].sem}
    strombom = run_episodes(load_scenario(world), load_controller("strombom", load_scenario(world)), EPISODES)
    assert row["strombom"]["mean"] == strombom.mean
    capsys.readouterr()


def test_strombom_tuned_per_world_runs_each_worlds_own_parameters_on_the_same_episodes(
    small_suite: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    assert (
        tune_strombom.main(
            ["--suite", str(small_suite), "--out", str(tmp_path / "tuned.json"), "--episodes", "3", "--rounds", "1"]
        )
        == 0
    )
    tuned = json.loads((tmp_path / "tuned.json").read_text(encoding="utf-8"))
    assert sorted(tuned["worlds"]) == ["corner", "drawn", "moved/left"]
    for world in tuned["worlds"].values():
        assert world["tuning_mean"] >= world["one_rule_mean"]  # the search keeps a value only if it helps
    data = suite_run(small_suite, tmp_path, capsys, "--seed", "5", "--tuned", str(tmp_path / "tuned.json"))
    rows = {row["world"]: row for row in data["rows"]}
    for world, path in (("corner", small_suite / "corner.yaml"), ("moved/left", small_suite / "moved" / "left.yaml")):
        settings = tuned["worlds"][world]["parameters"]
        own = load_scenario(path).with_overrides(**{f"strombom.{key}": value for key, value in settings.items()})
        alone = run_episodes(own, load_controller("strombom", own), EPISODES, seed=5)
        assert rows[world]["tuned"] == {"mean": alone.mean, "sem": alone.sem}
    assert rows["drawn"]["tuned"] is None  # skipped: simple-dog cannot follow placements
    ran = [rows["corner"], rows["moved/left"]]
    assert data["overall"]["tuned"]["mean"] == pytest.approx(sum(row["tuned"]["mean"] for row in ran) / 2)
    with (tmp_path / "scores.csv").open(encoding="utf-8") as handle:
        assert [row["tuned_mean"] for row in csv.DictReader(handle)] == [
            "" if rows[name]["tuned"] is None else repr(rows[name]["tuned"]["mean"]) for name in rows
        ]
    assert (
        evaluate.main(
            [
                "--suite",
                str(small_suite),
                "--controller",
                "strombom",
                "--episodes",
                "2",
                "--out",
                str(tmp_path / "s.json"),
                "--tuned",
                str(tmp_path / "tuned.json"),
            ]
        )
        == 0
    )
    assert "| Strömbom tuned | difference |" in capsys.readouterr().out


def test_a_tuned_suite_resumes_with_the_worlds_it_has_and_starts_again_for_other_settings(
    small_suite: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    out = tmp_path / "tuned.json"
    argv = ["--suite", str(small_suite), "--out", str(out), "--episodes", "3", "--rounds", "1"]
    assert tune_strombom.main(argv) == 0
    kept = json.loads(out.read_text(encoding="utf-8"))
    kept["worlds"]["corner"]["tuning_mean"] = -1.0  # a mark: a rerun keeps this world as it is
    del kept["worlds"]["drawn"]
    out.write_text(json.dumps(kept), encoding="utf-8")
    capsys.readouterr()
    assert tune_strombom.main(argv) == 0
    assert capsys.readouterr().out.startswith("drawn:")  # the one world missing, alone
    again = json.loads(out.read_text(encoding="utf-8"))
    assert again["worlds"]["corner"]["tuning_mean"] == -1.0
    assert sorted(again["worlds"]) == ["corner", "drawn", "moved/left"]
    assert tune_strombom.main([*argv[:-1], "2"]) == 0  # other settings: every world tuned again
    assert json.loads(out.read_text(encoding="utf-8"))["worlds"]["corner"]["tuning_mean"] != -1.0


@pytest.mark.parametrize(
    ("argv", "message"),
    [
        (["--suite", "{tmp}/absent"], "--suite: {tmp}/absent: no such folder"),
        (["--suite", "{tmp}/empty"], "--suite: {tmp}/empty: holds no world file"),
        (["{tmp}/x.yaml", "--suite", "{tmp}/empty"], "{tmp}/x.yaml: give either SCENARIO or --suite, not both"),
        (["{tmp}/world.yaml", "--view", "{tmp}/world.yaml"], "--view: only with --suite"),
        (["{tmp}/world.yaml", "--out", "{tmp}/o.json"], "--out: only with --suite"),
        (["{tmp}/world.yaml", "--tuned", "{tmp}/t.json"], "--tuned: only with --suite"),
        (["{tmp}/world.yaml", "--no-cache"], "--no-cache: only with --suite"),
        (["--suite", "{tmp}/two", "--tuned", "{tmp}/absent.json"], "--tuned: {tmp}/absent.json: not a tuned file"),
        (["--suite", "{tmp}/two", "--tuned", "{tmp}/world.yaml"], "--tuned: {tmp}/world.yaml: not a tuned file"),
        (["--suite", "{tmp}/two", "--tuned", "{tmp}/partial.json"], "--tuned: {tmp}/partial.json: no parameters for b"),
        ([], "SCENARIO: give a scenario file, or --suite DIR"),
        (["--suite", "{tmp}/broken"], "{tmp}/broken/w.yaml: sheep.count: must be >= 1"),
    ],
)
def test_bad_suite_input_is_one_line_and_exit_status_2(
    argv: list[str], message: str, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    (tmp_path / "empty").mkdir()
    (tmp_path / "broken").mkdir()
    (tmp_path / "broken" / "w.yaml").write_text("sheep: {count: -3}\n", encoding="utf-8")
    write_scenario(tmp_path, {"name": "world", **SMALL})
    (tmp_path / "two").mkdir()
    for name in ("a", "b"):
        write_scenario(tmp_path / "two", {"name": name, **SMALL})
    partial = {"worlds": {"a": {"parameters": {"gain": 0.05}}}}
    (tmp_path / "partial.json").write_text(json.dumps(partial), encoding="utf-8")
    words = [word.format(tmp=tmp_path) for word in argv]
    status, error = command_status(evaluate.main, [*words, "--controller", "simple-dog", "--episodes", "2"], capsys)
    assert status == 2 and error.startswith("error: " + message.format(tmp=tmp_path)), error
    assert not {path.name for path in tmp_path.glob("*.json")} - {"partial.json"}, "nothing written"


@pytest.mark.parametrize(
    ("text", "reason"),
    [("{\n", "unexpected character '{'"), ("pair(nosuch, 1.0)\n", "unknown name 'nosuch'"), ("", "empty")],
)
def test_a_controller_file_that_runs_in_no_world_is_one_line_and_exit_status_2(
    text: str, reason: str, small_suite: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    program = tmp_path / "broken.txt"
    program.write_text(text, encoding="utf-8")
    out = tmp_path / "scores.json"
    argv = ["--suite", str(small_suite), "--controller", str(program), "--episodes", "2", "--out", str(out)]
    status, error = command_status(evaluate.main, argv, capsys)
    assert status == 2 and error.startswith(f"error: --controller: {program} runs in none of the 3 worlds"), error
    assert reason in error
    assert not out.exists() and not out.with_suffix(".csv").exists()


def test_the_shipped_suites_have_twelve_worlds_each_mixing_pens_flocks_vision_and_obstacles() -> None:
    for group, dogs in (("one_dog", 1), ("three_dogs", 3)):
        worlds = {
            name: load_scenario(path) for name, path in suite_worlds(REPOSITORY / "scenarios" / "suite" / group).items()
        }
        assert len(worlds) >= 12
        assert {world.dogs.count for world in worlds.values()} == {dogs}
        assert {world.pen.entrance for world in worlds.values()} == {"top", "bottom", "left", "right"}
        assert min(world.sheep.count for world in worlds.values()) == 10
        assert max(world.sheep.count for world in worlds.values()) == 50
        visions = {world.dogs.vision for world in worlds.values()}
        assert None in visions and min(v for v in visions if v is not None) == 15
        assert sum(bool(world.fences or world.obstacles) for world in worlds.values()) >= 2


def test_the_seeds_table_gives_each_seed_the_median_and_strombom_per_world(tmp_path: Path) -> None:
    from evolution.studies.generalist import seeds_table

    def report(values: list[float]) -> dict:
        rows = [
            {
                "world": world,
                "sheep": 20,
                "controller": {"mean": value, "sem": 0.0},
                "strombom": {"mean": 0.3, "sem": 0.0},
            }
            for world, value in zip(("a", "b"), values)
        ]
        return {"rows": rows}

    for seed, values in ((0, [0.5, 0.1]), (1, [0.2, 0.2]), (2, [0.4, 0.0])):
        (tmp_path / f"one_dog-seed-{seed}.json").write_text(json.dumps(report(values)), encoding="utf-8")
    (tmp_path / "three_dogs-seed-0.json").write_text(json.dumps(report([1.0, 1.0])), encoding="utf-8")
    lines = seeds_table("one_dog", tmp_path).splitlines()
    assert lines[0] == "| world | sheep | seed 0 | seed 1 | seed 2 | median | Strömbom | median above |"
    assert lines[2] == "| a | 20 | 0.500 | 0.200 | 0.400 | 0.400 | 0.300 | yes |"
    assert lines[3] == "| b | 20 | 0.100 | 0.200 | 0.000 | 0.100 | 0.300 | no |"
    assert lines[4] == "| mean over the 2 worlds | | 0.300 | 0.200 | 0.200 | 0.200 | 0.300 | 1 of 2 worlds |"
    assert lines[5] == "| worst world | | 0.100 | 0.200 | 0.000 | 0.100 | 0.300 | |"
    baselines = {
        "rows": [
            {"world": "a", "controller": {"mean": 0.25, "sem": 0.0}, "tuned": {"mean": 0.6, "sem": 0.0}},
            {"world": "b", "controller": None, "tuned": {"mean": 0.2, "sem": 0.0}},
        ]
    }
    (tmp_path / "one_dog-baselines.json").write_text(json.dumps(baselines), encoding="utf-8")
    lines = seeds_table("one_dog", tmp_path).splitlines()
    assert lines[0].endswith("| median above | Strömbom tuned | simple-dog |")
    assert lines[2].endswith("| yes | 0.600 | 0.250 |")
    assert lines[3].endswith("| no | 0.200 | cannot run |")  # simple-dog skipped that world
    assert lines[4].endswith("| 1 of 2 worlds | 0.400 | |") and lines[5].endswith("| 0.300 | | 0.200 | |")
    other = tmp_path / "attempt"  # an attempt's seeds beside the baselines kept with the shipped ones
    other.mkdir()
    (other / "one_dog-seed-0.json").write_text(json.dumps(report([0.9, 0.8])), encoding="utf-8")
    assert (
        seeds_table("one_dog", other, tmp_path).splitlines()[2]
        == "| a | 20 | 0.900 | 0.900 | 0.300 | yes | 0.600 | 0.250 |"
    )
    assert "Strömbom tuned" not in seeds_table("one_dog", other)


def test_the_verdicts_table_gives_each_seeds_baseline_beside_its_suite_mean(tmp_path: Path) -> None:
    from evolution.studies.generalist import verdicts_table

    scores = tmp_path / "suite"
    scores.mkdir()
    for seed, (mean, beaten) in enumerate(((0.5, True), (0.2, False))):
        run = tmp_path / "general_one_dog" / f"seed-{seed}"
        run.mkdir(parents=True)
        check = {"mean": 0.4, "difference": mean - 0.4, "difference_sem": 0.004, "beaten": beaten}
        summary = {"best_fitness": {"mean": mean}, "baseline": check}
        (run / "summary.json").write_text(json.dumps(summary), encoding="utf-8")
        overall = {"controller": {"mean": mean - 0.1}, "strombom": {"mean": 0.25}}
        (scores / f"one_dog-seed-{seed}.json").write_text(
            json.dumps({"rows": [], "overall": overall}), encoding="utf-8"
        )
    lines = verdicts_table(("one_dog",), tmp_path, scores).splitlines()
    assert lines[2] == "| one dog | 0 | 0.500 | 0.400 | +0.100 +- 0.004 | beats it | 0.400 | 0.250 |"
    assert lines[3] == "| one dog | 1 | 0.200 | 0.400 | -0.200 +- 0.004 | failed: run another seed | 0.100 | 0.250 |"
    (tmp_path / "general_one_dog" / "seed-1" / "summary.json").write_text(json.dumps({"best_fitness": {}}))
    with pytest.raises(LookupError, match="no baseline"):
        verdicts_table(("one_dog",), tmp_path, scores)


def test_the_beside_table_gives_each_seed_of_an_attempt_beside_the_same_seed_of_its_base_run(
    tmp_path: Path,
) -> None:
    from evolution.studies.generalist import SIZE_COLUMNS, STOP_COLUMNS, beside_table

    for name, generations, seconds, size, fitness, suite_mean in (
        ("stopped", 78, 1234.4, 52, 0.945, 0.80),
        ("full", 200, 0, 29, 0.951, 0.85),
    ):
        run = tmp_path / name / "general_three_dogs" / "seed-3"
        run.mkdir(parents=True)
        summary = {"generations": generations, "seconds": seconds, "best_size": size, "best_fitness": {"mean": fitness}}
        (run / "summary.json").write_text(json.dumps(summary), encoding="utf-8")
        (tmp_path / name / "suite").mkdir()
        report = {"rows": [], "overall": {"controller": {"mean": suite_mean}}}
        (tmp_path / name / "suite" / "three_dogs-seed-3.json").write_text(json.dumps(report), encoding="utf-8")
    lines = beside_table("three_dogs", tmp_path / "stopped", STOP_COLUMNS, "full run's", tmp_path / "full").splitlines()
    assert lines[0] == (
        "| seed | generations run | wall seconds | best, own worlds | full run's | suite mean | full run's |"
    )
    assert lines[2] == "| 3 | 78 of 200 | 1,234 | 0.945 | 0.951 | 0.800 | 0.850 |"
    sizes = beside_table("three_dogs", tmp_path / "stopped", SIZE_COLUMNS, "at 30 nodes", tmp_path / "full")
    assert sizes.splitlines()[2] == "| 3 | 52 | 29 | 0.945 | 0.951 | 0.800 | 0.850 |"
    (tmp_path / "full" / "suite" / "three_dogs-seed-3.json").unlink()
    with pytest.raises(LookupError):
        beside_table("three_dogs", tmp_path / "stopped", STOP_COLUMNS, "full run's", tmp_path / "full")


def test_the_curve_stops_table_says_where_the_rule_stops_each_full_run(tmp_path: Path) -> None:
    from evolution.studies.generalist import curve_stops_table

    rising = [0.5] + [0.6] * 40  # the last rise at generation 1: stopped 30 generations later
    still_rising = [0.01 * g for g in range(41)]  # never stops
    curves = [
        {"seed": 4, "curve": rising, "cpu": [float(g + 1) for g in range(41)]},
        {"seed": 5, "curve": still_rising, "cpu": [float(g + 1) for g in range(41)]},
    ]
    (tmp_path / "curves-one-dog.json").write_text(json.dumps(curves), encoding="utf-8")
    lines = curve_stops_table("one_dog", tmp_path).splitlines()
    assert lines[2] == "| 4 | 31 | 0.600 | 0.600 | 0.78 |"
    assert lines[3] == "| 5 | never | 0.400 | 0.400 | 1.00 |"
    with pytest.raises(LookupError, match="no curves"):
        curve_stops_table("three_dogs", tmp_path)
