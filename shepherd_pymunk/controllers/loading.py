"""Controllers by name or file: the two baselines, Strömbom's heuristic, and saved programs.

simple-dog is written as a tree of the same primitives the evolved dogs use
(docs/world.md#simple-dog); its thresholds are the pen's far corner (25 in the paper) and 5
beyond it.
rand-dog pushes with a force whose components are each U(-0.5, 0.5), fresh every step.
strombom is the reference heuristic of the herding literature, a controller kind of its own
(`strombom.py`).
A kind defined in a room above this one is loaded from a file by its suffix, through the
loader that room registers (`register_file_kind`): a learned policy's `.zip`
(`learning.registration`, registered when the package is imported).
"""

from __future__ import annotations

import re
from collections.abc import Callable
from pathlib import Path

from ..inputs.reading import PROGRAM, InputError, read_text
from ..scenario.features import Agent, feature_index, sheep_feature_names, sheep_terminal_index
from ..scenario.schema import Scenario
from .kinds import Controller, ControllerError, PaperSheep
from .program import NOISE, Program, ProgramError, SheepProgram, parse_program
from .sheep_forces import is_sheep_forces_text, parse_sheep_forces
from .strombom import Strombom

BASELINES = ("simple-dog", "rand-dog", "strombom")
#: The sheep controller by name: the paper's sheep, its forces alone (the default).
PAPER_SHEEP_NAME = "paper"
#: The loaders of the kinds defined above this room, by file suffix (`register_file_kind`).
_FILE_KINDS: dict[str, Callable[[Path, Scenario], Controller]] = {}


def register_file_kind(suffix: str, load: Callable[[Path, Scenario], Controller]) -> None:
    """Have `load_controller` load a file ending in `suffix` with `load(path, scenario)`, which
    raises ControllerError naming the file if it cannot."""
    _FILE_KINDS[suffix] = load


# For each entrance, the world axis (0: x, 1: y) and sign of the canonical X and Y in which
# the entrance is the pen's bottom side: (X axis, X sign, Y axis, Y sign).
_CANONICAL_AXES = {"bottom": (0, 1, 1, 1), "top": (0, 1, 1, -1), "right": (1, 1, 0, 1), "left": (1, 1, 0, -1)}


def _canonical_frame(scenario: Scenario) -> tuple[tuple[int, float, float], tuple[int, float, float]]:
    """The canonical frame of simple-dog (docs/world.md#simple-dog): for X and Y, the world
    axis, sign and offset with canonical = offset + sign * world. In it the entrance is the
    pen's bottom side and the pen's centre lies in the left half: a rotation or reflection
    of the field, the identity for the paper's pen."""
    pen, extents = scenario.pen, (scenario.field.width, scenario.field.height)
    x_axis, x_sign, y_axis, y_sign = _CANONICAL_AXES[pen.entrance]
    x_offset = 0.0
    y_offset = extents[y_axis] if y_sign < 0 else 0.0
    if pen.centre[x_axis] > extents[x_axis] / 2.0:  # mirrored, so that the field lies to the pen's right
        x_sign, x_offset = -1, extents[x_axis]
    return (x_axis, float(x_sign), x_offset), (y_axis, float(y_sign), y_offset)


def _pen_far_side(pen_low: float, size: float, sign: float, offset: float) -> float:
    """The pen's greatest canonical coordinate along one axis."""
    return pen_low + size if sign > 0 else offset - pen_low


def simple_dog_text(scenario: Scenario) -> str:
    """The simple-dog program for the scenario's pen, as program text. It reads the nearest
    free sheep where it is: with `feature_frame: relative` as the feature plus the dog's
    own position. Written for the paper's pen (open at the bottom, the field to its right),
    it reads every other pen in the canonical frame of `_canonical_frame`, and turns its
    force back into the world's."""
    pen = scenario.pen
    (x_axis, x_sign, x_offset), (y_axis, y_sign, y_offset) = _canonical_frame(scenario)
    corner = (pen.x, pen.y)
    far_x = _pen_far_side(corner[x_axis], pen.size, x_sign, x_offset)
    far_y = _pen_far_side(corner[y_axis], pen.size, y_sign, y_offset)
    px, py, px5 = _number(far_x), _number(far_y), _number(far_x + 5)
    relative = scenario.feature_frame == "relative"
    world_sheep = ("add(nfs_x, dog_x)", "add(nfs_y, dog_y)") if relative else ("nfs_x", "nfs_y")

    def canonical(world: tuple[str, str], axis: int, sign: float, offset: float) -> str:
        return world[axis] if sign > 0 else f"sub({_number(offset)}, {world[axis]})"

    dog_x, dog_y = (
        canonical(("dog_x", "dog_y"), *frame) for frame in ((x_axis, x_sign, x_offset), (y_axis, y_sign, y_offset))
    )
    sx, sy = (canonical(world_sheep, *frame) for frame in ((x_axis, x_sign, x_offset), (y_axis, y_sign, y_offset)))

    def sheep_ahead(offset: float, lo: float, hi: float, sheep: str = sx, dog: str = dog_x) -> str:
        """lo if the sheep, shifted by offset, is at or before the dog, else hi."""
        return f"qif(add({sheep}, {_number(offset)}), {dog}, {_number(lo)}, {_number(hi)})"

    force_x = (
        f"qif({dog_x}, {px}, "
        f"qif({dog_y}, {py}, 0.0, qif({sx}, {px}, qif({sy}, {py}, 0.6, 0.0), {sheep_ahead(15, -0.6, 0.6)})), "
        f"qif({sx}, {px}, qif({sy}, {py}, 0.6, {sheep_ahead(15, -0.4, 0.4)}), {sheep_ahead(15, -1, 1)}))"
    )
    near_pen_y = f"qif({sy}, {py}, -3.0, 0.0)"
    force_y = (
        f"qif({dog_x}, {px}, "
        f"qif({dog_y}, {py}, 2.0, qif({sx}, {px}, qif({sy}, {py}, 0.6, {sheep_ahead(10, -0.6, 0.6, sy, dog_y)}), "
        f"qif({sx}, {px5}, {near_pen_y}, 1.0))), "
        f"qif({sx}, {px}, qif({sy}, {py}, 0.6, {sheep_ahead(15, -1, 1, sy, dog_y)}), "
        f"qif({sx}, {px5}, {near_pen_y}, {sheep_ahead(15, -1, 1, sy, dog_y)})))"
    )
    # The canonical force back in the world's axes: world[axis] = sign * canonical.
    world_force = [force_x, force_y]
    for axis, sign, force in ((x_axis, x_sign, force_x), (y_axis, y_sign, force_y)):
        world_force[axis] = force if sign > 0 else f"neg({force})"
    return f"pair({world_force[0]}, {world_force[1]})"


def rand_dog_text() -> str:
    """The rand-dog program: a fresh U(-0.5, 0.5) draw for each force component."""
    return f"pair({NOISE}, {NOISE})"


def _number(value: float) -> str:
    return repr(float(value))


#: A name in program text: a function or a terminal.
_NAME = re.compile(r"[A-Za-z_][A-Za-z0-9_]*")


def program_from_text(text: str, scenario: Scenario) -> Program:
    """Parse program text against the scenario's features; ProgramError if it does not fit."""
    return parse_program(text, feature_index(scenario))


def sheep_program_from_text(text: str, scenario: Scenario) -> SheepProgram:
    """Parse sheep-program text against the terminals the scenario's sheep sense
    (`Scenario.sheep_senses`); ProgramError if it does not fit, naming a terminal that a group
    left out of `sheep_program.senses` holds."""
    sensed = sheep_terminal_index(scenario)
    unsensed = sorted(set(_NAME.findall(text)) & (set(sheep_feature_names()) - set(sensed)))
    if unsensed:
        raise ProgramError(
            f"the sheep program reads {', '.join(unsensed)}, which sheep_program.senses does not give "
            f"(senses: {', '.join(scenario.sheep_senses) or 'none'})"
        )
    program = parse_program(text, sensed, SheepProgram)
    assert isinstance(program, SheepProgram)
    return program


def agent_program_from_text(text: str, scenario: Scenario, agent: Agent = "dog") -> Program:
    """Parse a dog's program (`program_from_text`) or, with `agent` "sheep", a sheep program."""
    return sheep_program_from_text(text, scenario) if agent == "sheep" else program_from_text(text, scenario)


def _read_program_file(path: Path, expected: str) -> str:
    """The text of program file `path`; ProgramError naming it (and `expected`) if unreadable."""
    try:
        return read_text(path, PROGRAM)
    except InputError as error:
        raise ProgramError(f"{error}; expected {expected}") from None


def sheep_from_text(text: str, scenario: Scenario) -> Controller:
    """Sheep forces (`forces(F_a=..., ...)`, docs/world.md#sheep-coefficients) or a sheep program
    (`sheep_program_from_text`), as the text says; ControllerError if it is neither."""
    return parse_sheep_forces(text) if is_sheep_forces_text(text) else sheep_program_from_text(text, scenario)


def load_sheep(spec: str, scenario: Scenario) -> Controller:
    """A sheep controller: `paper` (the paper's sheep), or the path of a file holding a sheep
    program, whose program may read what the scenario's sheep sense, or sheep forces.

    Raises ControllerError, naming the file, if the file is missing or what it holds is
    malformed (a dog's terminal in a program, a sense the scenario does not give, a force
    coefficient out of its range)."""
    if spec == PAPER_SHEEP_NAME:
        return PaperSheep()
    path = Path(spec)
    text = _read_program_file(path, f"a sheep-program or sheep-forces file, or {PAPER_SHEEP_NAME!r}")
    try:
        return sheep_from_text(text, scenario)
    except ControllerError as error:
        raise ProgramError(f"{path}: {error}") from None


def load_controller(spec: str, scenario: Scenario) -> Controller:
    """A controller by baseline name (`simple-dog`, `rand-dog`, `strombom`), by the path of a
    file of a registered kind (a learned policy's `.zip`), or by program-file path.

    Raises ProgramError, naming the file, if the file is missing or its program malformed
    (ControllerError from a registered kind's loader likewise).
    """
    if spec == "simple-dog":
        if scenario.feature_frame == "pen":
            raise ProgramError("simple-dog: written in the field's frame, it cannot read feature_frame: pen")
        if scenario.pen.placements is not None:
            raise ProgramError("simple-dog: written for one pen, it cannot follow pen.placements; give one pen")
        return program_from_text(simple_dog_text(scenario), scenario)
    if spec == "rand-dog":
        return parse_program(rand_dog_text(), {})
    if spec == "strombom":
        return Strombom.of(scenario)
    path = Path(spec)
    if path.suffix in _FILE_KINDS:
        return _FILE_KINDS[path.suffix](path, scenario)
    text = _read_program_file(path, f"a program file or one of {', '.join(BASELINES)}")
    try:
        return program_from_text(text, scenario)
    except ProgramError as error:
        raise ProgramError(f"{path}: {error}") from None
