"""Rerun recordings, read back with the SDK's own reader and checked by the `rerun` tool."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import numpy as np
import pyarrow as pa
import pytest
from rerun.chunk import RrdReader

from evolution import replay
from evolution.cli import run_command
from shepherd_pymunk.controllers.loading import load_controller
from shepherd_pymunk.engines.simulate import run_episodes
from shepherd_pymunk.pictures.recording import (
    CAPTURED_SHEEP,
    FREE_SHEEP,
    EvolutionRecording,
    drawn_sheep,
    record_episodes,
)
from shepherd_pymunk.scenario.schema import Scenario, parse_scenario

STEPS = 50
# Sheep start below the pen's entrance, so that episodes of 50 steps capture some, not all.
NEAR_PEN = {
    "name": "near-pen",
    "simulation": {"steps": STEPS},
    "sheep": {"count": 8, "spawn": {"x": [3, 50], "y": [27, 50]}},
    "dogs": {"spawn": {"x": [5, 50], "y": [55, 65]}},
}
ALL_FEATURES = ["position", "other_dogs", "nearest_free_sheep", "centre_of_mass", "steering_point"]
EPISODE_ENTITIES = [
    "field/fences",
    "field/pen",
    "field/entrance",
    "field/entrance/posts",
    "field/labels",
    "status",
    "sheep",
    "dogs",
    "dogs/velocity",
    "captured",
]
FEATURE_ENTITIES = ["features/nearest_free_sheep", "features/centre_of_mass", "features/steering_point"]
RERUN = str(Path(sys.executable).with_name("rerun"))


def read_rrd(path: Path) -> dict[str, list[pa.RecordBatch]]:
    """Every chunk of the file's recording, as record batches grouped by entity path."""
    chunks: dict[str, list[pa.RecordBatch]] = {}
    for chunk in RrdReader(path).stream().to_chunks():
        chunks.setdefault(chunk.entity_path, []).append(chunk.to_record_batch())
    return chunks


def blueprint_of(path: Path) -> tuple[set[tuple[str, str]], str]:
    """The default blueprint's views as (kind, origin) pairs, and the time panel's timeline."""
    reader = RrdReader(path)
    views, timeline = set(), ""
    for chunk in reader.stream(store=reader.blueprints()[0]).to_chunks():
        batch = chunk.to_record_batch()
        if "ViewBlueprint:class_identifier" in batch.schema.names:
            kind = batch.column("ViewBlueprint:class_identifier").to_pylist()[-1][0]
            views.add((kind, batch.column("ViewBlueprint:space_origin").to_pylist()[-1][0]))
        if "TimePanelBlueprint:timeline" in batch.schema.names:
            timeline = batch.column("TimePanelBlueprint:timeline").to_pylist()[-1][0]
    return views, timeline


def temporal(
    chunks: dict[str, list[pa.RecordBatch]], entity: str, component: str, timeline: str = "step"
) -> tuple[np.ndarray, list]:
    """The times and the values of one component on one timeline, in time order."""
    batches = [b for b in chunks[entity] if timeline in b.schema.names and component in b.schema.names]
    times = np.concatenate([b.column(timeline).to_numpy() for b in batches])
    values = [value for b in batches for value in b.column(component).to_pylist()]
    order = np.argsort(times, kind="stable")
    return times[order], [values[i] for i in order]


def run(scenario: Scenario, spec: str = "simple-dog", episodes: int = 2, seed: int = 1):
    return run_episodes(scenario, load_controller(spec, scenario), episodes, seed=seed, trajectories=True)


@pytest.mark.parametrize("frame", ["absolute", "relative"])
def test_episode_recording_reads_back_as_the_trajectories(frame: str, tmp_path: Path) -> None:
    data = {**NEAR_PEN, "dogs": {**NEAR_PEN["dogs"], "count": 2}, "features": ALL_FEATURES, "feature_frame": frame}
    scenario = parse_scenario(data)
    results = run(scenario, "rand-dog", seed=0)
    trajectories = results.trajectories
    chosen = 17
    assert 0 < results.captured.sum() < 2 * scenario.sheep.count, "some sheep captured, some not"
    assert trajectories.free(1, chosen).sum() < scenario.sheep.count, "a sheep captured by the chosen step"
    path = record_episodes(scenario, trajectories, tmp_path / "best.rrd", title="test", program_text="pair(1, 2)")
    chunks = read_rrd(path)

    expected = {"/scenario"} | {
        f"/episode/{e}/{name}" for e in range(2) for name in EPISODE_ENTITIES + FEATURE_ENTITIES
    }
    assert expected <= set(chunks)
    assert not {p for p in chunks if p.startswith("/episode/")} - expected
    views, timeline = blueprint_of(path)
    assert views == {("2D", "/episode/0"), ("2D", "/episode/1"), ("TimeSeries", "/"), ("TextDocument", "/scenario")}
    assert timeline == "step"

    for episode in range(2):
        steps, positions = temporal(chunks, f"/episode/{episode}/sheep", "Points2D:positions")
        assert list(steps) == list(range(STEPS + 1))
        drawn = drawn_sheep(scenario, trajectories, episode)
        np.testing.assert_allclose(positions[chosen], drawn[chosen], atol=0.01)
        free = trajectories.free(episode, chosen)
        np.testing.assert_allclose(drawn[chosen][free], trajectories.sheep[episode, chosen][free])
        in_pen = drawn[-1][~trajectories.free(episode, STEPS)]  # captured: each on its own place in the pen
        pen = scenario.pen
        assert ((in_pen > (pen.x, pen.y)) & (in_pen < (pen.x + pen.size, pen.y + pen.size))).all()
        assert len({tuple(p) for p in in_pen}) == len(in_pen)
        _, colours = temporal(chunks, f"/episode/{episode}/sheep", "Points2D:colors")
        free = trajectories.free(episode, STEPS)
        packed = [(r << 24) | (g << 16) | (b << 8) | 0xFF for r, g, b in (FREE_SHEEP, CAPTURED_SHEEP)]
        assert colours[-1] == [packed[0] if f else packed[1] for f in free]

        steps, captured = temporal(chunks, f"/episode/{episode}/captured", "Scalars:scalars")
        held = [captured[np.searchsorted(steps, frame, side="right") - 1][0] for frame in range(STEPS + 1)]
        assert held == list(trajectories.captured_count(episode)), "the plot's staircase, corner to corner"
        assert captured[-1][0] == results.fractions[episode] * scenario.sheep.count == results.captured[episode]
        _, status = temporal(chunks, f"/episode/{episode}/status", "Points2D:labels")
        assert status[-1] == [
            f"captured {results.captured[episode]} / 8   (episode ends with {results.captured[episode]} / 8)"
        ]

        _, dogs = temporal(chunks, f"/episode/{episode}/dogs", "Points2D:positions")
        _, strips = temporal(chunks, f"/episode/{episode}/features/nearest_free_sheep", "LineStrips2D:strips")
        free = trajectories.free(episode, chosen)
        assert len(strips[chosen]) == scenario.dogs.count
        for dog, (start, end) in zip(dogs[chosen], strips[chosen]):
            assert start == pytest.approx(dog, abs=0.01)
            distances = np.linalg.norm(trajectories.sheep[episode, chosen][free] - np.array(dog), axis=1)
            nearest = trajectories.sheep[episode, chosen][free][np.argmin(distances)]
            np.testing.assert_allclose(end, nearest, atol=0.01)  # where the sheep is, in either frame
        _, centres = temporal(chunks, f"/episode/{episode}/features/centre_of_mass", "Points2D:positions")
        np.testing.assert_allclose(
            centres[chosen][0], trajectories.sheep[episode, chosen][free].mean(axis=0), atol=0.01
        )

    verified = subprocess.run([RERUN, "rrd", "verify", str(path)], capture_output=True, text=True, timeout=60)
    assert verified.returncode == 0, verified.stderr


def test_features_shown_are_those_the_dog_reads(tmp_path: Path) -> None:
    scenario = parse_scenario(NEAR_PEN)  # the one-dog features: position and nearest free sheep
    trajectories = run(scenario, episodes=1).trajectories
    with_features = read_rrd(record_episodes(scenario, trajectories, tmp_path / "a.rrd", title="a"))
    assert "/episode/0/features/nearest_free_sheep" in with_features
    assert not {"/episode/0/features/centre_of_mass", "/episode/0/features/steering_point"} & set(with_features)
    without = read_rrd(record_episodes(scenario, trajectories, tmp_path / "b.rrd", title="b", features=False))
    assert not [p for p in without if "/features/" in p]


def test_evolution_recording_holds_statistics_and_replays(tmp_path: Path) -> None:
    scenario = parse_scenario(NEAR_PEN)
    one = run(scenario, episodes=1).trajectories
    path = tmp_path / "evolution.rrd"
    recording = EvolutionRecording(scenario, path)
    for generation in range(3):
        recording.log_generation(
            generation, {"max": 0.5 + generation / 10, "mean": 0.25, "size_mean": 10.0 + generation}
        )
    recording.log_replay(0, "pair(dog_x, 1.0)", one)
    recording.log_replay(2, "pair(nfs_x, 2.0)", run(scenario, episodes=1, seed=7).trajectories)
    recording.log_replay(2, "pair(nfs_x, 2.0)", one)  # replayed again: the latest replay is shown
    with pytest.raises(ValueError):
        recording.log_replay(1, "pair(1, 2)", run(scenario, episodes=2).trajectories)
    assert not path.exists(), "nothing appears before close"
    assert recording.close() == path
    assert [p.name for p in tmp_path.iterdir()] == ["evolution.rrd"]

    chunks = read_rrd(path)
    generations, maxima = temporal(chunks, "/evolution/fitness/max", "Scalars:scalars", "generation")
    assert list(generations) == [0, 1, 2]
    assert [m[0] for m in maxima] == pytest.approx([0.5, 0.6, 0.7])
    assert "/evolution/size/mean" in chunks
    views, timeline = blueprint_of(path)
    assert {
        ("2D", "/replay/0"),
        ("2D", "/replay/2"),
        ("TimeSeries", "/evolution/fitness"),
        ("TimeSeries", "/evolution/size"),
    } <= views
    assert timeline == "generation"
    for generation in (0, 2):
        steps, positions = temporal(chunks, f"/replay/{generation}/sheep", "Points2D:positions")
        latest = dict(zip(steps, positions))  # in logging order, as the viewer resolves a step
        assert sorted(latest) == list(range(STEPS + 1))
        np.testing.assert_allclose(latest[STEPS], drawn_sheep(scenario, one, 0)[-1], atol=0.01)
        assert f"/replay/{generation}/program" in chunks
    verified = subprocess.run([RERUN, "rrd", "verify", str(path)], capture_output=True, text=True, timeout=60)
    assert verified.returncode == 0, verified.stderr


def test_evolution_recording_left_by_an_error_writes_nothing(tmp_path: Path) -> None:
    with (
        pytest.raises(KeyError),
        EvolutionRecording(parse_scenario(NEAR_PEN), tmp_path / "evolution.rrd") as recording,
    ):
        recording.log_generation(0, {"max": 0.1})
        raise KeyError("interrupted")
    assert list(tmp_path.iterdir()) == []


def write_scenario(tmp_path: Path, text: str | None = None) -> Path:
    path = tmp_path / "near-pen.yaml"
    path.write_text(
        text
        if text is not None
        else "simulation: {steps: 50}\nsheep: {count: 8, spawn: {x: [3, 50], y: [27, 50]}}\n"
        "dogs: {spawn: {x: [5, 50], y: [55, 65]}}\n",
        encoding="utf-8",
    )
    return path


def run_replay(argv: list[str]) -> int:
    with pytest.raises(SystemExit) as exit_:
        run_command(replay.main, argv)
    return exit_.value.code


def test_replay_command_writes_and_says_how_to_open(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.delenv("DISPLAY", raising=False)
    monkeypatch.delenv("WAYLAND_DISPLAY", raising=False)
    out = tmp_path / "replay.rrd"
    status = run_replay(
        [str(write_scenario(tmp_path)), "--controller", "simple-dog", "--episodes", "2", "--out", str(out), "--spawn"]
    )
    printed = capsys.readouterr().out
    assert status == 0
    assert f"rerun {out}" in printed
    assert "not opening the viewer: no display" in printed
    assert {f"/episode/{e}/sheep" for e in range(2)} <= set(read_rrd(out))


@pytest.mark.parametrize("case", ["missing program", "bad scenario", "not rrd"])
def test_replay_bad_input_is_one_line_and_exit_2(case: str, tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    scenario = write_scenario(tmp_path, "sheep: {count: 0}\n" if case == "bad scenario" else None)
    program = str(tmp_path / "missing.txt") if case == "missing program" else "simple-dog"
    out = tmp_path / ("x.txt" if case == "not rrd" else "x.rrd")
    assert run_replay([str(scenario), "--controller", program, "--out", str(out)]) == 2
    error = capsys.readouterr().err
    assert error.startswith("error: ") and error.count("\n") == 1
    assert not out.exists()


@pytest.mark.parametrize("entrance", ["bottom", "top", "left", "right"])
def test_captured_sheep_are_drawn_inside_the_pen_filling_from_its_entrance(entrance: str) -> None:
    from shepherd_pymunk.engines.episodes import Trajectories

    scenario = parse_scenario(
        {
            "pen": {"x": 40.0, "y": 40.0, "size": 20.0, "entrance": entrance},
            "sheep": {"count": 4, "spawn": {"x": [0.0, 30.0], "y": [0.0, 30.0]}},
        }
    )
    tracks = Trajectories.allocate(1, 1, 3, 4, 1)
    tracks.captured_at[0] = [1, 2, -1, 1]
    drawn = drawn_sheep(scenario, tracks, 0)
    mx, my = scenario.pen.entrance_midpoint
    ox, oy = scenario.pen.outward
    depth = [(mx - drawn[2, s, 0]) * ox + (my - drawn[2, s, 1]) * oy for s in range(4)]
    for s in (0, 1, 3):
        x, y = drawn[2, s]
        assert 40.0 < x < 60.0 and 40.0 < y < 60.0, "inside the pen"
        assert 0.0 < depth[s] < 20.0
    assert depth[0] == pytest.approx(5.0), "the first captured: in the row by the entrance"
    assert (drawn[2, 2] == 0.0).all(), "a free sheep is where it is"


def test_a_sheep_programs_force_is_drawn_as_the_rule_computes_it(tmp_path: Path) -> None:
    from shepherd_pymunk.controllers.loading import sheep_program_from_text
    from shepherd_pymunk.pictures.recording import SHEEP_FORCE_ARROW

    scenario = parse_scenario(NEAR_PEN)
    flee = sheep_program_from_text("pair(neg(ndog_x), neg(ndog_y))", scenario)  # away from the dog, capped at 0.5
    trajectories = run_episodes(
        scenario, load_controller("simple-dog", scenario), 1, seed=1, trajectories=True, sheep=flee
    ).trajectories
    chunks = read_rrd(record_episodes(scenario, trajectories, tmp_path / "s.rrd", title="s", sheep_controller=flee))
    steps, vectors = temporal(chunks, "/episode/0/sheep/program_force", "Arrows2D:vectors")
    assert list(steps) == list(range(STEPS + 1))
    for frame in (0, 20, STEPS):
        away = trajectories.sheep[0, frame] - trajectories.dogs[0, frame, 0]
        expected = 0.5 * away / np.linalg.norm(away, axis=1, keepdims=True) * SHEEP_FORCE_ARROW
        free = trajectories.free(0, frame)
        np.testing.assert_allclose(np.array(vectors[frame])[free], expected[free], atol=1e-4)
        assert not np.array(vectors[frame])[~free].any(), "a captured sheep has no force"
    paper = read_rrd(record_episodes(scenario, trajectories, tmp_path / "p.rrd", title="p"))
    assert "/episode/0/sheep/program_force" not in paper


def test_a_recording_against_other_sheep_says_which(tmp_path: Path) -> None:
    from shepherd_pymunk.controllers.sheep_forces import SheepForces

    scenario = parse_scenario(NEAR_PEN)
    sheep = SheepForces((0.05, 0.05, 20.0, 7.5, 15.0))
    trajectories = run_episodes(
        scenario, load_controller("simple-dog", scenario), 1, seed=1, trajectories=True, sheep=sheep
    ).trajectories
    chunks = read_rrd(record_episodes(scenario, trajectories, tmp_path / "f.rrd", title="f", sheep_controller=sheep))
    text = "".join(
        str(value) for batch in chunks["/scenario"] for value in batch.column("TextDocument:text").to_pylist()
    )
    assert "## Sheep coefficients" in text
    for row in (
        "| F_a | 0.05 | 0.1 | 0.50 |",
        "| d_s | 20 | 20 | 1.00 |",
        "| F_d | 7.5 | 5 | 1.50 |",
        "| d_d | 15 | 30 | 0.50 |",
    ):
        assert row in text, row
    assert "/episode/0/sheep/program_force" not in chunks  # no force added, none drawn
