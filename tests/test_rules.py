"""The world's rules (docs/world.md#spawn to #capture), each against numbers computed by hand.

Default parameters throughout unless a test says otherwise: F_a = 0.1, F_r = 0.05,
F_d = 5, F_f = 1, d_s = 20, d_d = 30, d_f = 5, W = H = 100, P = 25, v_s = 1, v_d = 3,
dt = 1, jitter 0.2.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from helpers import MULTI_DOG, NO_MEMORY, make_scenario, rng

from shepherd_pymunk.controllers.forces import controls_workspace, dog_forces
from shepherd_pymunk.controllers.loading import program_from_text
from shepherd_pymunk.scenario.features import (
    FEATURE_GROUPS,
    SHEEP_FEATURE_GROUPS,
    all_feature_names,
    feature_group_names,
    feature_offsets,
)
from shepherd_pymunk.scenario.schema import Scenario
from shepherd_pymunk.world.geometry import CONSTANTS, N_CONSTANTS, Constant, world_constants
from shepherd_pymunk.world.rng import uniform
from shepherd_pymunk.world.rules import (
    accelerate,
    capture,
    capture_among,
    dog_features,
    forces_workspace,
    move,
    sheep_forces,
    spawn,
)

FAR_DOG = (5.0, 95.0)  # more than d_d = 30 from every sheep the clustering tests place


def points(*xy: tuple[float, float]) -> np.ndarray:
    """An (n, 2) float array of points."""
    return np.array(xy, dtype=np.float64).reshape(-1, 2)


def forces_on(
    c: np.ndarray, fences: np.ndarray, sheep: np.ndarray, dogs: np.ndarray, free: np.ndarray | None = None
) -> np.ndarray:
    """sheep_forces of one configuration (all sheep free unless `free` says otherwise)."""
    free = np.ones(len(sheep), dtype=np.bool_) if free is None else np.asarray(free, dtype=np.bool_)
    out = np.full_like(sheep, np.nan)  # the rule must overwrite every entry
    sheep_forces(c, fences, sheep, free, dogs, out, forces_workspace(len(sheep)))
    return out


# Clustering is computed in single precision (rules.sheep_forces): agreement to float32's.
SINGLE = {"rel": 1e-6, "abs": 1e-7}


def clustering(r: float) -> float:
    """The clustering magnitude of docs/world.md#clustering along u (positive = repulsive) at distance r < d_s."""
    return 0.05 * (20.0**2 / r**2 - 1.0) - 0.1


# --- clustering ---


@pytest.mark.parametrize(
    ("offset", "expected"),
    [
        # other sheep at +10 in x: 0.05 * (400/100 - 1) - 0.1 = 0.05, pushing this one to -x
        ((10.0, 0.0), (-0.05, 0.0)),
        # 6-8-10 triangle: 0.05 along u = (-0.6, -0.8)
        ((6.0, 8.0), (-0.03, -0.04)),
        # other at (-4, 3), r = 5: 0.05 * (16 - 1) - 0.1 = 0.65 along u = (4, -3)/5 = (0.8, -0.6)
        ((-4.0, 3.0), (0.65 * 0.8, 0.65 * -0.6)),
        # r = 15: 0.05 * (400/225 - 1) - 0.1 = -0.0611..., attraction toward the other (at +y)
        ((0.0, 15.0), (0.0, -(0.05 * (400 / 225 - 1) - 0.1))),
        # just inside d_s: almost the constant pull F_a = 0.1 toward the other
        ((19.9, 0.0), (-(0.05 * (400 / 19.9**2 - 1) - 0.1), 0.0)),
        # balance distance d_s / sqrt(1 + F_a/F_r) = 20 / sqrt(3): no force
        ((20.0 / math.sqrt(3.0), 0.0), (0.0, 0.0)),
        # r = d_s exactly (12-16-20) and beyond: no force
        ((12.0, 16.0), (0.0, 0.0)),
        ((15.0, 20.0), (0.0, 0.0)),
        # the same place: no direction, no force
        ((0.0, 0.0), (0.0, 0.0)),
    ],
)
def test_clustering_pair(
    c: np.ndarray, fences: np.ndarray, offset: tuple[float, float], expected: tuple[float, float]
) -> None:
    sheep = points((50.0, 50.0), (50.0 + offset[0], 50.0 + offset[1]))
    out = forces_on(c, fences, sheep, points(FAR_DOG))
    assert out[0] == pytest.approx(expected, **SINGLE)
    assert out[1] == pytest.approx((-expected[0], -expected[1]), **SINGLE)  # equal and opposite


@pytest.mark.parametrize("factor", [0.6, 0.9, 0.99])
def test_clustering_repulsive_inside_balance_attractive_beyond(
    c: np.ndarray, fences: np.ndarray, factor: float
) -> None:
    balance = 20.0 / math.sqrt(1.0 + 0.1 / 0.05)  # 11.547; balance / 0.6 = 19.2 < d_s
    for r, sign in ((balance * factor, -1.0), (balance / factor, 1.0)):
        out = forces_on(c, fences, points((50.0, 50.0), (50.0 + r, 50.0)), points(FAR_DOG))
        assert np.sign(out[0, 0]) == sign  # -x is away from the other sheep at +x
        assert out[0, 0] == pytest.approx(-clustering(r), **SINGLE)


def test_clustering_superposes(c: np.ndarray, fences: np.ndarray) -> None:
    """Three sheep: A (50, 50), B (60, 50), C (50, 45)."""
    out = forces_on(c, fences, points((50.0, 50.0), (60.0, 50.0), (50.0, 45.0)), points(FAR_DOG))
    ab = 0.05 * (400 / 100 - 1) - 0.1  # r = 10: 0.05
    ac = 0.05 * (400 / 25 - 1) - 0.1  # r = 5: 0.65
    bc = 0.05 * (400 / 125 - 1) - 0.1  # r = sqrt(125): 0.01, along (10, 5)/sqrt(125) from C to B
    ux, uy = 10 / math.sqrt(125), 5 / math.sqrt(125)
    assert out[0] == pytest.approx((-ab, ac), **SINGLE)  # B pushes A to -x, C pushes A to +y
    assert out[1] == pytest.approx((ab + bc * ux, bc * uy), **SINGLE)
    assert out[2] == pytest.approx((-bc * ux, -ac - bc * uy), **SINGLE)


# --- dog avoidance ---


@pytest.mark.parametrize(
    ("dogs", "expected"),
    [
        # r = 10: 5 * (900/100 - 1) = 40 along +x
        (((50.0, 50.0),), (40.0, 0.0)),
        # r = 20 (12-16-20): 5 * (900/400 - 1) = 6.25 along (0.6, 0.8)
        (((48.0, 34.0),), (6.25 * 0.6, 6.25 * 0.8)),
        # r = 25 below the sheep: 5 * (900/625 - 1) = 2.2 along -y
        (((60.0, 75.0),), (0.0, -2.2)),
        # r = d_d exactly (18-24-30), beyond it, and on top of the sheep: nothing
        (((42.0, 26.0),), (0.0, 0.0)),
        (((91.0, 50.0),), (0.0, 0.0)),
        (((60.0, 50.0),), (0.0, 0.0)),
        # two dogs add up: 40 along +x and 2.2 along -y
        (((50.0, 50.0), (60.0, 75.0)), (40.0, -2.2)),
    ],
)
def test_dog_avoidance(c: np.ndarray, fences: np.ndarray, dogs: tuple, expected: tuple[float, float]) -> None:
    out = forces_on(c, fences, points((60.0, 50.0)), points(*dogs))
    assert out[0] == pytest.approx(expected, abs=1e-12)


# --- fences ---


@pytest.mark.parametrize(
    ("position", "expected"),
    [
        ((2.0, 50.0), (0.6, 0.0)),  # left: 1 * (5 - 2) / 5
        ((0.0, 50.0), (1.0, 0.0)),  # at the fence: F_f
        ((5.0, 50.0), (0.0, 0.0)),  # at d_f: 0
        ((99.0, 50.0), (-0.8, 0.0)),  # right: -(99 - 95) / 5
        ((60.0, 1.0), (0.0, 0.8)),  # top: (5 - 1) / 5
        ((60.0, 97.0), (0.0, -0.4)),  # bottom: -(97 - 95) / 5
        ((2.0, 97.0), (0.6, -0.4)),  # a corner: both
        ((23.0, 10.0), (-0.6, 0.0)),  # pen's right fence from inside: (20 - 23) / 5
        ((27.0, 10.0), (0.6, 0.0)),  # from outside: (30 - 27) / 5
        ((25.0, 10.0), (1.0, 0.0)),  # on the fence, x < P false: t = P + d_f
        ((24.0, 24.9), (-0.8, 0.0)),  # still y < P
        ((27.0, 3.0), (0.6, 0.4)),  # pen fence and top fence
        ((20.0, 10.0), (0.0, 0.0)),  # x = P - d_f
        ((30.0, 10.0), (0.0, 0.0)),  # x = P + d_f
        ((23.0, 25.0), (0.0, 0.0)),  # y = P: the entrance, no fence
        ((27.0, 30.0), (0.0, 0.0)),  # below the pen
        ((23.0, 40.0), (0.0, 0.0)),
    ],
)
def test_fence_forces(
    c: np.ndarray, fences: np.ndarray, position: tuple[float, float], expected: tuple[float, float]
) -> None:
    out = forces_on(c, fences, points(position), points((60.0, 50.0)))  # dog > d_d from all of these
    assert out[0] == pytest.approx(expected, abs=1e-12)


@pytest.mark.parametrize(
    ("position", "expected"),
    [
        ((1.0, 50.0), (1.5, 0.0)),  # 2 * (4 - 1) / 4
        ((97.0, 50.0), (-0.5, 0.0)),  # -2 * (97 - 96) / 4
        ((60.0, 99.0), (0.0, -1.5)),  # -2 * (99 - 96) / 4
        ((23.0, 10.0), (-1.0, 0.0)),  # 2 * (21 - 23) / 4
        ((26.0, 10.0), (1.5, 0.0)),  # 2 * (29 - 26) / 4
        ((21.5, 10.0), (2 * (21 - 21.5) / 4, 0.0)),  # inside the pen, 21 < x < 25
        ((20.5, 10.0), (0.0, 0.0)),  # x < P - d_f = 21
    ],
)
def test_fence_forces_read_the_scenario(world_of, position: tuple[float, float], expected: tuple[float, float]) -> None:
    c, fences = world_of(make_scenario(forces={"F_f": 2.0, "d_f": 4.0}))
    out = forces_on(c, fences, points(position), points((60.0, 50.0)))
    assert out[0] == pytest.approx(expected, abs=1e-12)


# --- captured sheep ---


def test_captured_sheep_neither_feel_nor_exert_force(c: np.ndarray, fences: np.ndarray) -> None:
    # A (50, 50) free, B (55, 50) captured, C (60, 50) free; D (10, 50) free, E (1, 50)
    # captured next to the left fence and to the dog at (3, 50).
    sheep = points((50.0, 50.0), (55.0, 50.0), (60.0, 50.0), (10.0, 50.0), (1.0, 50.0))
    out = forces_on(c, fences, sheep, points((3.0, 50.0)), free=[True, False, True, True, False])
    ac = 0.05 * (400 / 100 - 1) - 0.1  # A and C 10 apart: 0.05, B in between adds nothing
    dog_on_d = 5 * (900 / 49 - 1)  # D is 7 from the dog; E (9 from D) adds nothing
    assert out[0] == pytest.approx((-ac, 0.0), **SINGLE)
    assert out[2] == pytest.approx((ac, 0.0), **SINGLE)
    assert out[3] == pytest.approx((dog_on_d, 0.0), abs=1e-12)
    assert (out[[1, 4]] == 0.0).all()


def reference_forces(
    scenario: Scenario, sheep: np.ndarray, free: np.ndarray, dogs: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """docs/world.md#sheep-forces, term by term, for the paper's pen at the top left;
    and for each sheep a bound on the error of single-precision clustering: each term off by
    a few float32 roundings, plus what rounding both positions (by up to 4e-6 near x = 100)
    does to a distance r."""
    f, w, h, p = scenario.forces, scenario.field.width, scenario.field.height, scenario.pen.size
    out = np.zeros_like(sheep)
    clustering_error = np.zeros(len(sheep))
    for i in np.flatnonzero(free):
        x, y = sheep[i]
        for k in np.flatnonzero(free):
            d = sheep[i] - sheep[k]
            r = math.hypot(*d)
            if 0 < r < f.d_s:
                term = f.F_r * (f.d_s**2 / r**2 - 1) - f.F_a
                out[i] += term * d / r
                clustering_error[i] += abs(term) * (1e-5 + 1e-4 / r)
        for dog in dogs:
            d = sheep[i] - dog
            r = math.hypot(*d)
            if 0 < r < f.d_d:
                out[i] += f.F_d * (f.d_d**2 / r**2 - 1) * d / r
        out[i, 0] += f.F_f * (max(f.d_f - x, 0) - max(x - (w - f.d_f), 0)) / f.d_f
        out[i, 1] += f.F_f * (max(f.d_f - y, 0) - max(y - (h - f.d_f), 0)) / f.d_f
        if y < p and p - f.d_f < x < p + f.d_f:
            out[i, 0] += f.F_f * ((p - f.d_f if x < p else p + f.d_f) - x) / f.d_f
    return out, clustering_error


@pytest.mark.parametrize("seed", range(4))
def test_sheep_forces_match_the_spec_on_random_flocks(world_of, seed: int) -> None:
    """A crowded field (flock, three dogs, a quarter captured) against the term-by-term reference."""
    scenario = make_scenario(**MULTI_DOG)
    c, fences = world_of(scenario)
    generator = np.random.default_rng(seed)
    sheep = generator.uniform(0.0, 100.0, size=(60, 2))
    sheep[:15] = generator.uniform(15.0, 35.0, size=(15, 2))  # around the pen's right fence
    free = generator.random(60) > 0.25
    dogs = generator.uniform(0.0, 100.0, size=(3, 2))
    out = forces_on(c, fences, sheep, dogs, free)
    expected, clustering_error = reference_forces(scenario, sheep, free, dogs)
    tolerance = clustering_error[:, None] + 1e-9 * np.abs(expected) + 1e-12  # the rest in double
    assert (np.abs(out - expected) <= tolerance).all()


# --- accelerate ---


@pytest.mark.parametrize(
    ("velocity", "force", "v_max", "expected"),
    [
        ((0.5, 0.0), (0.3, 0.4), 1.0, (0.8, 0.4)),  # |v| = 0.894 < 1: v + F dt unchanged
        ((0.0, 0.0), (3.0, 4.0), 1.0, (0.6, 0.8)),  # |v| = 5: rescaled to 1, direction (3, 4)/5
        ((2.0, 0.0), (2.0, 2.0), 3.0, (3 * 4 / math.sqrt(20), 3 * 2 / math.sqrt(20))),  # dog: (4, 2) to length 3
        ((-1.0, 1.0), (0.0, -1.0), 1.0, (-1.0, 0.0)),  # exactly v_max: kept
        ((0.1, -0.2), (-40.0, 30.0), 1.0, (-39.9 / math.hypot(39.9, 29.8), 29.8 / math.hypot(39.9, 29.8))),
    ],
)
def test_accelerate(c: np.ndarray, velocity: tuple, force: tuple, v_max: float, expected: tuple) -> None:
    velocities, forces = points(velocity), points(force)
    accelerate(c, velocities, forces, np.ones(1, dtype=np.bool_), v_max)
    assert velocities[0] == pytest.approx(expected, rel=1e-12, abs=1e-15)
    assert math.hypot(*velocities[0]) <= v_max * (1 + 1e-12)
    if math.hypot(velocity[0] + force[0], velocity[1] + force[1]) > v_max:
        assert math.hypot(*velocities[0]) == pytest.approx(v_max, rel=1e-12)


def test_accelerate_uses_dt_and_skips_inactive(world_of) -> None:
    c, _ = world_of(make_scenario(simulation={"dt": 0.5}))
    velocities = points((0.0, 0.0), (0.2, 0.2))
    accelerate(c, velocities, points((1.0, 0.5), (100.0, 100.0)), np.array([True, False]), 1.0)
    assert velocities[0] == pytest.approx((0.5, 0.25), rel=1e-12)  # v += F dt
    assert (velocities[1] == (0.2, 0.2)).all()


# --- move and the fence rule ---


def moved(
    c: np.ndarray, fences: np.ndarray, position: tuple, velocity: tuple, seed: int = 0
) -> tuple[np.ndarray, np.ndarray]:
    """One agent's (position, velocity) after `move`."""
    positions, velocities = points(position), points(velocity)
    move(c, fences, positions, velocities, np.ones(1, dtype=np.bool_), rng(seed))
    return positions[0], velocities[0]


# (position, velocity, reset axis, fence coordinate, +1 if the reset lands above it, other coordinate)
RESETS = {
    "left": ((0.5, 50.0), (-1.0, 0.3), 0, 0.0, 1, 50.3),
    "right": ((99.5, 50.0), (1.0, -0.3), 0, 100.0, -1, 49.7),
    "top": ((50.0, 0.5), (0.2, -1.0), 1, 0.0, 1, 50.2),
    "bottom": ((50.0, 99.5), (-0.2, 1.0), 1, 100.0, -1, 49.8),
    "pen-from-left": ((24.5, 10.0), (1.0, 0.5), 0, 25.0, -1, 10.5),
    "pen-from-right": ((25.5, 10.0), (-1.0, 0.5), 0, 25.0, 1, 10.5),
    "pen-from-right-dog": ((26.0, 2.0), (-3.0, -0.5), 0, 25.0, 1, 1.5),  # crosses at y = 1.83
    "pen-from-left-ends-below": ((24.5, 24.0), (1.0, 1.5), 0, 25.0, -1, 25.5),  # crosses at y = 24.75
    "pen-from-left-starts-below": ((24.5, 25.0), (1.0, -0.5), 0, 25.0, -1, 24.5),  # crosses at y = 24.75
}


@pytest.mark.parametrize("case", RESETS.values(), ids=RESETS.keys())
def test_fence_resets(c: np.ndarray, fences: np.ndarray, case: tuple) -> None:
    position, velocity, axis, fence, side, other = case
    offsets = []
    for seed in range(200):
        new, v = moved(c, fences, position, velocity, seed)
        assert new[1 - axis] == pytest.approx(other, abs=1e-12)  # the other coordinate moves freely
        assert v[axis] == 0.0 and v[1 - axis] == velocity[1 - axis]
        offsets.append(side * (new[axis] - fence))
    offsets = np.array(offsets)
    assert (offsets >= 0.0).all() and (offsets <= 0.2).all()  # U(0, jitter) on the side it came from
    assert offsets.min() < 0.02 and offsets.max() > 0.18  # and spread over that range


@pytest.mark.parametrize(
    ("position", "velocity", "expected"),
    [
        ((24.5, 30.0), (1.0, 0.0), (25.5, 30.0)),  # crossing x = P below the pen: no fence
        ((25.5, 40.0), (-1.0, 0.5), (24.5, 40.5)),
        ((25.5, 25.6), (-1.0, -1.0), (24.5, 24.6)),  # crosses x = P at y = 25.1 >= P: enters the pen
        ((60.0, 60.0), (0.3, -0.4), (60.3, 59.6)),
        ((10.0, 10.0), (1.0, 1.0), (11.0, 11.0)),  # inside the pen
        ((99.0, 1.0), (1.0, -1.0), (100.0, 0.0)),  # landing exactly on the fences is inside
    ],
)
def test_moves_without_reset(
    c: np.ndarray, fences: np.ndarray, position: tuple, velocity: tuple, expected: tuple
) -> None:
    new, v = moved(c, fences, position, velocity)
    assert new == pytest.approx(expected, abs=1e-12)
    assert (v == velocity).all()


def test_move_corner_dt_inactive_and_zero_jitter(world_of) -> None:
    c, fences = world_of(make_scenario(simulation={"dt": 0.5, "fence_jitter": 0.0}))
    positions = points((0.2, 0.2), (60.0, 60.0), (24.9, 10.0), (50.0, 50.0))
    velocities = points((-1.0, -1.0), (1.0, -1.0), (1.0, 0.0), (1.0, 1.0))
    move(c, fences, positions, velocities, np.array([True, True, True, False]), rng(3))
    assert (positions[0] == 0.0).all() and (velocities[0] == 0.0).all()  # both outer fences, no jitter
    assert positions[1] == pytest.approx((60.5, 59.5))  # p += v dt with dt = 0.5
    assert positions[2, 0] == 25.0 and positions[2, 1] == 10.0 and velocities[2, 0] == 0.0
    assert (positions[3] == 50.0).all() and (velocities[3] == 1.0).all()  # inactive: untouched


# --- capture ---


@pytest.mark.parametrize(
    ("pen", "inside", "outside"),
    [
        ({}, [(10.0, 10.0), (24.999, 24.999), (0.0, 24.9)], [(25.0, 10.0), (10.0, 25.0), (50.0, 50.0)]),
        ({"x": 10.0, "y": 10.0, "size": 20.0}, [(15.0, 15.0), (10.0, 29.9)], [(5.0, 5.0), (30.0, 15.0), (15.0, 30.0)]),
    ],
)
def test_capture(world_of, pen: dict, inside: list, outside: list) -> None:
    scenario = make_scenario(pen=pen)
    c, _ = world_of(scenario)
    corner = (scenario.pen.x, scenario.pen.y)
    positions = points(*inside, *outside, corner)
    n_in, n = len(inside), len(inside) + len(outside) + 1
    velocities = np.full((n, 2), 0.5)
    free = np.ones(n, dtype=np.bool_)
    free[-1] = False  # captured earlier, at frame 7
    captured_at = np.full(n, -1, dtype=np.int64)
    captured_at[-1] = 7
    before = positions.copy()
    assert capture(c, positions, velocities, free, captured_at, 42) == n_in
    assert (positions[:n_in] == corner).all() and (velocities[:n_in] == 0.0).all()
    assert (captured_at[:n_in] == 42).all() and not free[:n_in].any()
    rest = slice(n_in, n - 1)
    assert (positions[rest] == before[rest]).all() and (velocities[rest] == 0.5).all()
    assert free[rest].all() and (captured_at[rest] == -1).all()
    assert captured_at[-1] == 7 and not free[-1]  # an already captured sheep is not counted again
    assert capture(c, positions, velocities, free, captured_at, 43) == 0


def test_capture_among_only_the_candidates_in_their_order(c: np.ndarray) -> None:
    # 0 and 3 inside the pen (0, 0, 25), 1 outside, 2 inside but no candidate, 4 captured earlier
    positions = points((10.0, 10.0), (50.0, 50.0), (5.0, 5.0), (20.0, 3.0), (0.0, 0.0))
    velocities = np.full((5, 2), 0.5)
    free = np.array([True, True, True, True, False])
    captured_at = np.array([-1, -1, -1, -1, 7])
    captured = np.full(5, -1, dtype=np.intp)
    newly = capture_among(c, positions, velocities, free, captured_at, 42, np.array([3, 1, 0, 4]), captured)
    assert newly == 2 and list(captured[:newly]) == [3, 0]
    assert (positions[[0, 3]] == 0.0).all() and (velocities[[0, 3]] == 0.0).all()
    assert list(free) == [False, True, True, False, False] and list(captured_at) == [42, -1, -1, 42, 7]
    assert (positions[2] == 5.0).all() and (velocities[[1, 2]] == 0.5).all()


# --- dog features ---


def feature(out: np.ndarray, dogs: int, name: str) -> float:
    """One named entry of dog_features' output, by the engines' layout."""
    return float(out[all_feature_names(dogs).index(name)])


def features_of(c: np.ndarray, dog: int, dogs: np.ndarray, sheep: np.ndarray, free: list[bool]) -> np.ndarray:
    """dog_features of one dog."""
    out = np.full(len(all_feature_names(len(dogs))), np.nan)
    dog_features(c, dog, dogs, sheep, np.array(free, dtype=np.bool_), NO_MEMORY, out)
    return out


def test_multi_dog_features(multi_dog: Scenario, world_of) -> None:
    c, _ = world_of(multi_dog.with_overrides(features=[*multi_dog.features, "path", "fence"]))
    dogs = points((5.0, 5.0), (10.0, 20.0), (15.0, 3.0))
    # the captured sheep at (11, 21) is nearest to dog 1 but does not count
    sheep = points((90.0, 90.0), (11.0, 21.0), (36.5, 57.0), (70.0, 20.0))
    out = features_of(c, 1, dogs, sheep, [True, False, True, True])
    names = all_feature_names(3)
    expected = {
        "dog_x": 10.0,
        "dog_y": 20.0,
        "other1_x": 5.0,
        "other1_y": 5.0,
        "other2_x": 15.0,
        "other2_y": 3.0,  # dogs 0 and 2, in order
        # distances^2 from (10, 20): (90, 90) 11300, (36.5, 57) 2071.25, (70, 20) 3600
        "nfs_x": 36.5,
        "nfs_y": 57.0,
        "com_x": (90.0 + 36.5 + 70.0) / 3,
        "com_y": (90.0 + 57.0 + 20.0) / 3,
        # from the entrance midpoint (12.5, 25) to the sheep: (24, 32), length 40; 10 further
        "steer_x": 36.5 + 10 * 24 / 40,
        "steer_y": 57.0 + 10 * 32 / 40,
        # the centre of mass sees the entrance past the pen's right fence (it crosses x = 25 at
        # y = 32.2 > 25): the path's waypoint is the entrance, its steering point the steering point's
        "way_x": 12.5,
        "way_y": 25.0,
        "waysteer_x": 36.5 + 10 * 24 / 40,
        "waysteer_y": 57.0 + 10 * 32 / 40,
        "fence_x": 0.0,  # the left fence, 10 away (the pen's right fence is 15, the top 20)
        "fence_y": 20.0,
        "pen_x": 12.5,  # the entrance's midpoint, and the way in: up
        "pen_y": 25.0,
        "into_x": 0.0,
        "into_y": -1.0,
        "dog_rank": 1.0,  # its index among the dogs
        "sees": 1.0,  # it sees the whole field: the three free sheep
        "seen": 3.0,
    }
    read = dict(zip(names, out))
    unread = ("mem_x", "mem_y", "mem_age", "stb_x", "stb_y")
    assert [read.pop(name) for name in unread] == [pytest.approx(np.nan, nan_ok=True)] * len(unread)
    assert read == pytest.approx(expected, rel=1e-12)  # memory and Strömbom's target read NaN: not read here
    out = features_of(c, 2, dogs, sheep, [True, False, True, True])
    assert [feature(out, 3, n) for n in ("dog_x", "other1_x", "other1_y", "other2_x", "other2_y")] == [
        15.0,
        5.0,
        5.0,
        10.0,
        20.0,
    ]


def test_one_dog_features_and_nearest(c: np.ndarray) -> None:
    sheep = points((60.0, 60.0), (30.0, 40.0), (31.0, 39.0))
    out = features_of(c, 0, points((20.0, 20.0)), sheep, [True, True, True])
    # from (20, 20): (30, 40) at 500, (31, 39) at 482: the second is nearer
    assert [feature(out, 1, n) for n in ("dog_x", "dog_y", "nfs_x", "nfs_y")] == [20.0, 20.0, 31.0, 39.0]


def test_features_with_no_free_sheep_read_the_field_size(world_of) -> None:
    c, _ = world_of(make_scenario(field={"width": 120.0, "height": 80.0}))
    out = features_of(c, 0, points((3.0, 4.0)), points((0.0, 0.0), (0.0, 0.0)), [False, False])
    assert [feature(out, 1, n) for n in ("nfs_x", "nfs_y", "com_x", "com_y")] == [120.0, 80.0, 120.0, 80.0]


@pytest.mark.parametrize(
    ("overrides", "sheep", "steer"),
    [
        ({"steering_distance": 5.0}, (36.5, 57.0), (36.5 + 5 * 0.6, 57.0 + 5 * 0.8)),
        # pen (10, 10, 20): entrance midpoint (20, 30); sheep at (44, 62) is (24, 32) from it
        ({"pen": {"x": 10.0, "y": 10.0, "size": 20.0}}, (44.0, 62.0), (44.0 + 6.0, 62.0 + 8.0)),
        # straight below the default entrance midpoint (12.5, 25)
        ({}, (12.5, 45.0), (12.5, 55.0)),
    ],
)
def test_steering_point(world_of, overrides: dict, sheep: tuple, steer: tuple) -> None:
    c, _ = world_of(make_scenario(**overrides))
    out = features_of(c, 0, points((80.0, 80.0)), points(sheep), [True])
    assert (feature(out, 1, "steer_x"), feature(out, 1, "steer_y")) == pytest.approx(steer, rel=1e-12)


def test_without_the_path_or_fence_group_their_features_are_not_computed(world_of) -> None:
    c, _ = world_of(make_scenario())
    out = features_of(c, 0, points((80.0, 80.0)), points((60.0, 30.0)), [True])
    names = dict(zip(all_feature_names(1), out, strict=True))
    assert all(math.isnan(names[name]) for name in ("way_x", "way_y", "waysteer_x", "waysteer_y", "fence_x", "fence_y"))
    assert names["steer_x"] == names["steer_x"] and names["pen_x"] == 12.5  # the others are


def test_world_constants_are_the_array_s_entries_in_order() -> None:
    # Each member its own index, none skipped: an alias (two names, one index) fails too.
    assert [member.value for member in Constant] == list(range(N_CONSTANTS))
    # The groups' offsets follow the feature table: the dogs' groups, then the sheep's.
    groups = (*FEATURE_GROUPS, *SHEEP_FEATURE_GROUPS)
    assert [name for name in CONSTANTS if name.endswith("_AT")] == [f"{group.upper()}_AT" for group in groups]


@pytest.mark.parametrize("n_dogs", [1, 2, 3])
def test_feature_offsets_are_where_the_names_put_each_group(n_dogs: int) -> None:
    names, offsets = all_feature_names(n_dogs), feature_offsets(n_dogs)
    for group in FEATURE_GROUPS:
        group_names = feature_group_names(group, n_dogs)
        assert names[offsets[group] : offsets[group] + len(group_names)] == group_names


@pytest.mark.parametrize("n_dogs", [1, 2, 3])
def test_features_land_under_their_names(world_of, n_dogs: int) -> None:
    features = ["position", "path", "fence", "strombom", "memory"]
    c, _ = world_of(make_scenario(dogs={"count": n_dogs}, features=features))
    memory = np.array([[1.0 + d, 2.0 + d, 3.0 + d] for d in range(n_dogs)])  # each dog's own row
    # Strömbom's target (docs/world.md#strombom), r_a = 20 / sqrt(3): G = (70, 50), N = 2, the
    # furthest sheep 22.4 from G. One dog (cohesion 1.1): f_N = 20.2, it collects the first
    # furthest, (60, 30), going 2 r_a beyond it away from G. Several dogs (cohesion 1.5): f_N =
    # 27.5, they drive, 1.0 r_a sqrt(2) behind G away from the goal (12.5, 25 + 5): G is 57.5
    # from the entrance's middle along its line, more than 0.3 * 25 / 2.
    r_a = 20.0 / math.sqrt(3.0)
    if n_dogs == 1:
        away, length = (-10.0, -20.0), math.hypot(10.0, 20.0)
        stb = (60.0 + 2.0 * r_a * away[0] / length, 30.0 + 2.0 * r_a * away[1] / length)
    else:
        away, length = (70.0 - 12.5, 50.0 - 30.0), math.hypot(57.5, 20.0)
        behind = r_a * math.sqrt(2.0)
        stb = (70.0 + behind * away[0] / length, 50.0 + behind * away[1] / length)
    dogs = points(*[(10.0 + 7 * d, 40.0 - 3 * d) for d in range(n_dogs)])
    sheep = points((60.0, 30.0), (80.0, 70.0))  # the first is the nearest to every dog
    # from the entrance midpoint (12.5, 25) to the nearest sheep: (47.5, 5); 10 further
    length = math.hypot(47.5, 5.0)
    steer = {"steer_x": 60.0 + 10 * 47.5 / length, "steer_y": 30.0 + 10 * 5.0 / length}
    for dog in range(n_dogs):
        expected = {
            "dog_x": dogs[dog, 0],
            "dog_y": dogs[dog, 1],
            "nfs_x": 60.0,
            "nfs_y": 30.0,
            "com_x": 70.0,
            "com_y": 50.0,
            **steer,
            # (70, 50) sees the entrance past the pen's fence: the waypoint is the entrance
            "way_x": 12.5,
            "way_y": 25.0,
            "waysteer_x": steer["steer_x"],
            "waysteer_y": steer["steer_y"],
            # the nearest fence: of dog 0 at (10, 40) the left one (10 away); of dogs 1 and 2
            # at (17, 37) and (24, 34) the pen's right fence's end (25, 25), 14.4 and 9.1 away
            "fence_x": 0.0 if dog == 0 else 25.0,
            "fence_y": 40.0 if dog == 0 else 25.0,
            "pen_x": 12.5,
            "pen_y": 25.0,
            "into_x": 0.0,
            "into_y": -1.0,
            "dog_rank": dog,
            "sees": 1.0,
            "seen": 2.0,
            "mem_x": 1.0 + dog,
            "mem_y": 2.0 + dog,
            "mem_age": 3.0 + dog,
            "stb_x": stb[0],
            "stb_y": stb[1],
        }
        for i, other in enumerate([d for d in range(n_dogs) if d != dog], start=1):
            expected[f"other{i}_x"], expected[f"other{i}_y"] = dogs[other]
        out = np.full(len(all_feature_names(n_dogs)), np.nan)
        dog_features(c, dog, dogs, sheep, np.ones(2, dtype=np.bool_), memory, out)
        assert dict(zip(all_feature_names(n_dogs), out)) == pytest.approx(expected, rel=1e-12)


# --- dog forces ---

TWO_DOGS = make_scenario(dogs={"count": 2}, features=["position", "other_dogs", "nearest_free_sheep"])


def dog_forces_of(text: str, state: np.ndarray) -> np.ndarray:
    """dog_forces of the program `text` in TWO_DOGS: dogs at (10, 40) and (30, 20), the sheep
    at (60, 30) captured, the one at (80, 70) free."""
    program = program_from_text(text, TWO_DOGS)
    out = np.full((2, 2), np.nan)
    workspace = controls_workspace(len(all_feature_names(2)), program.stack_size, 2)
    dog_forces(
        world_constants(TWO_DOGS),
        program.code,
        program.code_args,
        points((10.0, 40.0), (30.0, 20.0)),
        points((60.0, 30.0), (80.0, 70.0)),
        np.array([False, True]),
        state,
        out,
        workspace,
    )
    return out


@pytest.mark.parametrize(
    ("text", "expected"),
    [
        ("pair(nfs_x, other1_y)", [[80.0, 20.0], [80.0, 40.0]]),  # each dog reads its own features
        ("pair(div(dog_x, 0.0), sub(dog_x, other1_x))", [[1.0, -20.0], [1.0, 20.0]]),  # protected division
        ("pair(mul(1e308, 1e308), dog_y)", [[0.0, 40.0], [0.0, 20.0]]),  # inf: no force along x
        ("pair(sub(mul(1e308, 1e308), mul(1e308, 1e308)), neg(mul(1e308, 1e308)))", [[0.0, 0.0], [0.0, 0.0]]),
        ("pair(qif(dog_x, 20.0, mul(1e308, 1e308), 2.0), dog_x)", [[0.0, 10.0], [2.0, 30.0]]),  # for one dog
    ],
)
def test_dog_forces(text: str, expected: list) -> None:
    state = rng(5)
    assert dog_forces_of(text, state).tolist() == expected
    assert state[0] == 5  # no noise, no draw


def test_dog_forces_draw_noise_dog_by_dog() -> None:
    state, reference = rng(9), rng(9)
    out = dog_forces_of("pair(uniform_noise, add(dog_x, uniform_noise))", state)
    draws = [uniform(reference, -0.5, 0.5) for _ in range(4)]
    assert out.tolist() == [[draws[0], 10.0 + draws[1]], [draws[2], 30.0 + draws[3]]]
    assert state[0] == reference[0]


# --- spawn ---


@pytest.mark.parametrize(
    ("overrides", "sheep_box", "dog_box", "v_s"),
    [
        ({}, (50, 100, 0, 100), (0, 25, 0, 25), 1.0),
        (
            {
                "sheep": {"v_max": 3.0, "spawn": {"x": [0, 100], "y": [50, 100]}},
                "dogs": {"count": 3, "spawn": {"x": [40, 60], "y": [30, 45]}},
            },
            (0, 100, 50, 100),
            (40, 60, 30, 45),
            3.0,
        ),
    ],
)
def test_spawn(world_of, overrides: dict, sheep_box: tuple, dog_box: tuple, v_s: float) -> None:
    scenario = make_scenario(**overrides)
    c, _ = world_of(scenario)
    n_sheep, n_dogs = scenario.sheep.count, scenario.dogs.count
    all_sheep, all_velocities, all_dogs = [], [], []
    for seed in range(400):
        sheep, sheep_v = np.full((n_sheep, 2), np.nan), np.full((n_sheep, 2), np.nan)
        dogs, dog_v = np.full((n_dogs, 2), np.nan), np.full((n_dogs, 2), 7.0)
        spawn(c, rng(seed), sheep, sheep_v, dogs, dog_v)
        assert (dog_v == 0.0).all()  # dogs start at rest
        all_sheep.append(sheep), all_velocities.append(sheep_v), all_dogs.append(dogs)
    for samples, (x0, x1, y0, y1) in ((np.concatenate(all_sheep), sheep_box), (np.concatenate(all_dogs), dog_box)):
        assert (samples[:, 0] >= x0).all() and (samples[:, 0] <= x1).all()
        assert (samples[:, 1] >= y0).all() and (samples[:, 1] <= y1).all()
        # uniform over the whole region: the quarter boxes are all about equally full
        quadrant = 2 * (samples[:, 0] > (x0 + x1) / 2) + (samples[:, 1] > (y0 + y1) / 2)
        counts = np.bincount(quadrant, minlength=4) / len(samples)
        assert counts == pytest.approx([0.25] * 4, abs=0.08)
    velocities = np.concatenate(all_velocities)
    assert (np.abs(velocities) <= v_s / 2).all()
    assert velocities.min() < -0.45 * v_s and velocities.max() > 0.45 * v_s
    assert np.isfinite(velocities).all()
