"""The browser test: a short recording served by `rerun --serve-web` and opened in headless
Chromium, as a person would see it (shepherd_pymunk.pictures.viewer). Marked `browser`:
`-m "not browser"` leaves it out. It skips only when Chromium is not installed."""

from __future__ import annotations

from pathlib import Path

import pytest
from test_recording import NEAR_PEN, STEPS, run

from shepherd_pymunk.pictures.palette import CAPTURED_SHEEP, FREE_SHEEP, dog_colour
from shepherd_pymunk.pictures.recording import record_episodes
from shepherd_pymunk.pictures.viewer import FIELD_VIEW, blank, chromium, colour_pixels, load, screenshot, showing
from shepherd_pymunk.scenario.schema import parse_scenario

pytestmark = pytest.mark.browser

SHEEP_PIXELS, DOG_PIXELS = 30, 60  # the targets, per visible agent


def test_the_viewer_shows_the_sheep_and_the_dogs(tmp_path: Path) -> None:
    if chromium() is None:
        pytest.skip("Chromium is not installed (apt-get install -y chromium; .ci/run does it)")
    scenario = parse_scenario({**NEAR_PEN, "dogs": {**NEAR_PEN["dogs"], "count": 2}})
    trajectories = run(scenario, "rand-dog", episodes=1, seed=0).trajectories
    free = int(trajectories.free(0, STEPS).sum())
    assert 0 < free < scenario.sheep.count, "the chosen step shows free and captured sheep"
    recording = record_episodes(scenario, trajectories, tmp_path / "short.rrd", title="browser test")

    # The viewer opens at the last step; the data has arrived once a free sheep shows.
    shot = screenshot(recording, tmp_path / "viewer.png", ready=showing(FREE_SHEEP))

    assert shot.errors == [], "the viewer loaded the recording without errors"
    pixels = load(shot.path)
    assert pixels.shape == (900, 1400, 3)
    assert not blank(pixels)
    assert colour_pixels(pixels, FREE_SHEEP, FIELD_VIEW) >= SHEEP_PIXELS * free
    assert colour_pixels(pixels, CAPTURED_SHEEP, FIELD_VIEW) >= SHEEP_PIXELS * (scenario.sheep.count - free)
    for dog in range(scenario.dogs.count):
        assert colour_pixels(pixels, dog_colour(dog), FIELD_VIEW) >= DOG_PIXELS, f"dog {dog} is seen"
