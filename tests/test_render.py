"""Pictures: stills and animations of the requested size, and the render command's errors."""

from __future__ import annotations

import shutil
from pathlib import Path

import numpy as np
import pytest
from helpers import python_output
from PIL import Image

from evolution import render
from evolution.cli import run_command
from shepherd_pymunk.controllers.loading import load_controller
from shepherd_pymunk.engines.episodes import Trajectories
from shepherd_pymunk.engines.simulate import run_episodes
from shepherd_pymunk.pictures.render import RenderError, render_episode
from shepherd_pymunk.scenario.schema import parse_scenario

SCENARIO_YAML = (
    "simulation: {steps: 50}\nsheep: {count: 8, spawn: {x: [3, 50], y: [27, 50]}}\n"
    "dogs: {spawn: {x: [5, 50], y: [55, 65]}}\n"
)
SCENARIO = parse_scenario({"name": "short", "simulation": {"steps": 50}})


@pytest.fixture(scope="module")
def trajectories() -> Trajectories:
    results = run_episodes(SCENARIO, load_controller("simple-dog", SCENARIO), 1, seed=2, trajectories=True)
    assert results.trajectories is not None
    return results.trajectories


def test_still_has_the_requested_size(tmp_path: Path, trajectories: Trajectories) -> None:
    path = render_episode(SCENARIO, trajectories, tmp_path / "field.png", size=(321, 257), title="simple-dog")
    assert path.stat().st_size > 0
    with Image.open(path) as image:
        assert image.format == "PNG" and image.size == (321, 257)
        assert len(np.unique(np.asarray(image.convert("RGB")).reshape(-1, 3), axis=0)) > 10, "not a blank picture"


def test_animation_has_the_requested_size_and_frames(tmp_path: Path, trajectories: Trajectories) -> None:
    path = render_episode(SCENARIO, trajectories, tmp_path / "episode.gif", size=(200, 160), fps=10, stride=5)
    assert path.stat().st_size > 0
    with Image.open(path) as image:
        assert image.format == "GIF" and image.size == (200, 160)
        assert image.n_frames == 11  # steps 0, 5, ..., 50
    assert [p.name for p in tmp_path.iterdir()] == ["episode.gif"], "no temporary file left behind"


@pytest.mark.skipif(shutil.which("ffmpeg") is not None, reason="ffmpeg is installed here")
def test_mp4_without_ffmpeg_says_so(tmp_path: Path, trajectories: Trajectories) -> None:
    with pytest.raises(RenderError, match="ffmpeg"):
        render_episode(SCENARIO, trajectories, tmp_path / "episode.mp4")
    assert not list(tmp_path.iterdir())


def test_drawing_does_not_import_rerun() -> None:
    code = "import sys, shepherd_pymunk.pictures.render, shepherd_pymunk.pictures.policy; print('rerun' in sys.modules)"
    assert python_output(code) == "False\n"


def test_a_still_of_several_dogs(tmp_path: Path) -> None:
    scenario = parse_scenario({"name": "three", "simulation": {"steps": 20}, "dogs": {"count": 3}})
    results = run_episodes(scenario, load_controller("simple-dog", scenario), 1, seed=1, trajectories=True)
    assert results.trajectories is not None
    path = render_episode(scenario, results.trajectories, tmp_path / "three.png", size=(200, 200))
    with Image.open(path) as image:
        assert image.size == (200, 200)


def run_render(argv: list[str]) -> int:
    with pytest.raises(SystemExit) as exit_:
        run_command(render.main, argv)
    return exit_.value.code


def test_render_command_writes_a_still(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    scenario = tmp_path / "short.yaml"
    scenario.write_text(SCENARIO_YAML, encoding="utf-8")
    out = tmp_path / "still.png"
    assert run_render([str(scenario), "--controller", "rand-dog", "--size", "120x90", "--out", str(out)]) == 0
    assert f"wrote {out}" in capsys.readouterr().out
    with Image.open(out) as image:
        assert image.size == (120, 90)


@pytest.mark.parametrize("case", ["missing program", "bad scenario", "unknown extension", "bad size"])
def test_render_bad_input_is_one_line_and_exit_2(case: str, tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    scenario = tmp_path / "short.yaml"
    scenario.write_text("dogs: {count: 0}\n" if case == "bad scenario" else SCENARIO_YAML, encoding="utf-8")
    program = str(tmp_path / "missing.txt") if case == "missing program" else "simple-dog"
    out = tmp_path / ("x.bmp" if case == "unknown extension" else "x.png")
    size = "0x100" if case == "bad size" else "100x100"
    assert run_render([str(scenario), "--controller", program, "--size", size, "--out", str(out)]) == 2
    error = capsys.readouterr().err
    assert error.startswith("error: ") and error.count("\n") == 1
    assert not out.exists()


LONG_TITLE = "docs/results/obstacles/" + "a_long_program_name_" * 4 + "best.txt · world · seed 1 · layout 82"


@pytest.mark.parametrize("title", ["short", LONG_TITLE])
def test_the_heading_fits_the_picture_whatever_its_title(trajectories: Trajectories, title: str) -> None:
    from shepherd_pymunk.pictures.render import _Scene

    scene = _Scene(SCENARIO, trajectories, 0, (300, 300), title)
    scene.show(trajectories.frames - 1, None)
    extent = scene.heading.get_window_extent(scene.figure.canvas.get_renderer())
    assert extent.x0 >= 0.0 and extent.x1 <= 300.0
    assert scene.heading.get_text().startswith(title)
