"""Controllers by name or file: the two baselines, Strömbom's heuristic, and saved programs.

simple-dog is written as a tree of the same primitives the evolved dogs use
(docs/world.md#simple-dog); its thresholds are the pen's far corner (25 in the paper) and 5
beyond it.
rand-dog pushes with a force whose components are each U(-0.5, 0.5), fresh every step.
strombom is the reference heuristic of the herding literature, a controller kind of its own
(`strombom.py`).
"""

from __future__ import annotations

from pathlib import Path

from ..scenario.features import all_feature_names
from ..scenario.schema import Scenario
from .kinds import Controller
from .program import NOISE, Program, ProgramError, parse_program
from .strombom import Strombom

BASELINES = ("simple-dog", "rand-dog", "strombom")


def simple_dog_text(scenario: Scenario) -> str:
    """The simple-dog program for the scenario's pen, as program text. It reads the nearest
    free sheep where it is: with `feature_frame: relative` as the feature plus the dog's
    own position."""
    px = _number(scenario.pen.x + scenario.pen.size)
    py = _number(scenario.pen.y + scenario.pen.size)
    px5 = _number(scenario.pen.x + scenario.pen.size + 5)
    relative = scenario.feature_frame == "relative"
    sx, sy = ("add(nfs_x, dog_x)", "add(nfs_y, dog_y)") if relative else ("nfs_x", "nfs_y")

    def sheep_ahead(offset: float, lo: float, hi: float, sheep: str = sx, dog: str = "dog_x") -> str:
        """lo if the sheep, shifted by offset, is at or before the dog, else hi."""
        return f"qif(add({sheep}, {_number(offset)}), {dog}, {_number(lo)}, {_number(hi)})"

    force_x = (
        f"qif(dog_x, {px}, "
        f"qif(dog_y, {py}, 0.0, qif({sx}, {px}, qif({sy}, {py}, 0.6, 0.0), {sheep_ahead(15, -0.6, 0.6)})), "
        f"qif({sx}, {px}, qif({sy}, {py}, 0.6, {sheep_ahead(15, -0.4, 0.4)}), {sheep_ahead(15, -1, 1)}))"
    )
    near_pen_y = f"qif({sy}, {py}, -3.0, 0.0)"
    force_y = (
        f"qif(dog_x, {px}, "
        f"qif(dog_y, {py}, 2.0, qif({sx}, {px}, qif({sy}, {py}, 0.6, {sheep_ahead(10, -0.6, 0.6, sy, 'dog_y')}), "
        f"qif({sx}, {px5}, {near_pen_y}, 1.0))), "
        f"qif({sx}, {px}, qif({sy}, {py}, 0.6, {sheep_ahead(15, -1, 1, sy, 'dog_y')}), "
        f"qif({sx}, {px5}, {near_pen_y}, {sheep_ahead(15, -1, 1, sy, 'dog_y')})))"
    )
    return f"pair({force_x}, {force_y})"


def rand_dog_text() -> str:
    """The rand-dog program: a fresh U(-0.5, 0.5) draw for each force component."""
    return f"pair({NOISE}, {NOISE})"


def _number(value: float) -> str:
    return repr(float(value))


def feature_index(scenario: Scenario) -> dict[str, int]:
    """The scenario's enabled terminal names, mapped to their index in the engines' layout."""
    layout = {name: i for i, name in enumerate(all_feature_names(scenario.dogs.count))}
    return {name: layout[name] for name in scenario.feature_names()}


def program_from_text(text: str, scenario: Scenario) -> Program:
    """Parse program text against the scenario's features; ProgramError if it does not fit."""
    return parse_program(text, feature_index(scenario))


def load_controller(spec: str, scenario: Scenario) -> Controller:
    """A controller by baseline name (`simple-dog`, `rand-dog`, `strombom`) or by program-file path.

    Raises ProgramError, naming the file, if the file is missing or its program malformed.
    """
    if spec == "simple-dog":
        return program_from_text(simple_dog_text(scenario), scenario)
    if spec == "rand-dog":
        return parse_program(rand_dog_text(), {})
    if spec == "strombom":
        return Strombom.of(scenario)
    path = Path(spec)
    try:
        text = path.read_text(encoding="utf-8")
    except OSError as error:
        raise ProgramError(
            f"{path}: cannot read program ({error.strerror}); expected a program file or one of {', '.join(BASELINES)}"
        ) from None
    try:
        return program_from_text(text, scenario)
    except ProgramError as error:
        raise ProgramError(f"{path}: {error}") from None
