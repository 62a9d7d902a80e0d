"""The browser test's pixel measures (shepherd_pymunk.pictures.viewer), on hand-made pictures:
no browser needed."""

from __future__ import annotations

import numpy as np

from shepherd_pymunk.pictures.palette import FREE_SHEEP
from shepherd_pymunk.pictures.viewer import FIELD_VIEW, blank, colour_pixels, showing

BACKGROUND = (246, 243, 236)


def picture() -> np.ndarray:
    """A 900 x 1400 picture of the background colour."""
    return np.tile(np.array(BACKGROUND, dtype=np.uint8), (900, 1400, 1))


def test_a_colour_is_counted_exactly_and_shaded_within_the_box() -> None:
    pixels = picture()
    pixels[100:110, 100:110] = FREE_SHEEP  # 100 pixels in their exact colour
    pixels[200:205, 200:210] = np.round(0.8 * np.array(FREE_SHEEP))  # 50 shaded like a lit ball
    pixels[100:110, 1000:1010] = FREE_SHEEP  # 100 outside the field view
    assert colour_pixels(pixels, FREE_SHEEP, FIELD_VIEW) == 150
    assert colour_pixels(pixels, FREE_SHEEP) == 250
    pixels[300:310, 300:310] = np.round(0.3 * np.array(FREE_SHEEP))  # too dark to be that colour
    assert colour_pixels(pixels, FREE_SHEEP, FIELD_VIEW) == 150


def test_showing_tells_a_loaded_view_from_an_empty_one() -> None:
    pixels = picture()
    loaded = showing(FREE_SHEEP)
    assert not loaded(pixels)
    pixels[400:403, 400:403] = FREE_SHEEP
    assert loaded(pixels)


def test_a_one_colour_picture_is_blank_and_a_drawn_one_is_not() -> None:
    pixels = picture()
    assert blank(pixels)
    pixels[:, :100] = (0, 0, 0)
    assert not blank(pixels)
