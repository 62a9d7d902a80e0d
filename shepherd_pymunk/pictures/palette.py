"""The colours every picture and recording of the world shares, as RGB bytes.

Recordings (Rerun) take them as they are; matplotlib pictures through `rgb`.
"""

from __future__ import annotations

# Recordings draw on FIELD; free and captured sheep stand out against it and each other.
FIELD = (246, 244, 236)
FREE_SHEEP = (30, 60, 160)
CAPTURED_SHEEP = (80, 200, 120)
DOG_COLOURS = ((255, 140, 0), (235, 70, 70), (90, 160, 255), (200, 100, 255))
NEAREST_FREE_SHEEP = (225, 180, 0)
CENTRE_OF_MASS = (0, 210, 255)
STEERING_POINT = (255, 0, 200)
PATH = (0, 150, 130)
SHEEP_PROGRAM_FORCE = (200, 30, 30)


def rgb(colour: tuple[int, int, int]) -> tuple[float, float, float]:
    """An RGB byte triple as matplotlib's floats in [0, 1]."""
    red, green, blue = colour
    return red / 255, green / 255, blue / 255


def dog_colour(dog: int) -> tuple[int, int, int]:
    """Dog `dog`'s colour (the colours repeat beyond the fourth dog)."""
    return DOG_COLOURS[dog % len(DOG_COLOURS)]
