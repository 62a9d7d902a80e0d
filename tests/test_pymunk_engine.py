"""The pymunk engine: fences hold, the pen sensor captures, and it stays close to the kernel."""

from __future__ import annotations

import numpy as np
import pytest

from shepherd_pymunk.controllers.loading import load_controller, program_from_text
from shepherd_pymunk.controllers.program import Program
from shepherd_pymunk.engines.episodes import EpisodeResults
from shepherd_pymunk.engines.pymunk_engine import check_no_tunnelling
from shepherd_pymunk.engines.simulate import run_episodes, simulate
from shepherd_pymunk.scenario.schema import Scenario, ScenarioError
from shepherd_pymunk.world.rng import episode_seeds

BASE = Scenario()
W, H = BASE.field.width, BASE.field.height
P = BASE.pen.x + BASE.pen.size  # the pen's right fence is x = P for y < P
CONTACT = BASE.pymunk.fence_radius + BASE.pymunk.agent_radius  # a resting agent's centre to a fence line


def at(x: float, y: float) -> dict[str, list[float]]:
    """A spawn region that is a single point."""
    return {"x": [x, x], "y": [y, y]}


def run(
    scenario: Scenario, programs: list[Program], episodes: int, seed: int = 0, engine: str = "pymunk"
) -> EpisodeResults:
    """`episodes` recorded episodes, the programs taking turns."""
    episode_program = np.arange(episodes) % len(programs)
    return simulate(scenario, programs, episode_program, episode_seeds(seed, episodes), engine, trajectories=True)


def pen_fence_crossings(track: np.ndarray, counted: np.ndarray) -> np.ndarray:
    """Which frame-to-frame moves (episodes, frames - 1, agents) cross x = P at a point with y < P."""
    old, new = track[:, :-1], track[:, 1:]
    crosses = (old[..., 0] < P) != (new[..., 0] < P)
    with np.errstate(divide="ignore", invalid="ignore"):  # no crossing where x does not change
        t = (P - old[..., 0]) / (new[..., 0] - old[..., 0])
        y = old[..., 1] + t * (new[..., 1] - old[..., 1])
    return crosses & (y < P) & counted


def assert_fences_hold(result: EpisodeResults) -> None:
    """No agent ever outside the field, none ever through the pen's right fence."""
    tr = result.trajectories
    assert tr is not None
    for track in (tr.dogs, tr.sheep):
        assert track[..., 0].min() >= 0 and track[..., 0].max() <= W
        assert track[..., 1].min() >= 0 and track[..., 1].max() <= H
    every_move = np.ones(tr.dogs.shape[:2], dtype=bool)[:, 1:, None]
    assert not pen_fence_crossings(tr.dogs, every_move).any()
    # A captured sheep jumps to the pen's corner: that jump is no move through a fence.
    frames = np.arange(1, tr.frames)[None, :, None]
    captured_at = tr.captured_at[:, None, :]
    free_after_move = (captured_at < 0) | (captured_at > frames)
    assert not pen_fence_crossings(tr.sheep, free_after_move).any()


# Dog start, the constant force that drives it at full speed (|F| = v_d), the fence it
# ends against: (axis, line). None for the corner runs, which meet two fences.
DRIVES = [
    ((50.0, 50.0), (3.0, 0.0), (0, W)),
    ((50.0, 50.0), (-3.0, 0.0), (0, 0.0)),
    ((50.0, 50.0), (0.0, 3.0), (1, H)),
    ((50.0, 50.0), (0.0, -3.0), (1, 0.0)),
    ((10.0, 12.0), (3.0, 0.0), (0, P)),  # the pen's right fence from inside
    ((40.0, 12.0), (-3.0, 0.0), (0, P)),  # ... and from outside
    ((10.0, 24.9), (3.0, 0.0), (0, P)),  # just above its lower end, both sides
    ((40.0, 24.9), (-3.0, 0.0), (0, P)),
    ((40.0, 25.05), (-3.0, 0.0), None),  # grazing its end: deflected below it
    ((10.0, 25.05), (3.0, 0.0), None),
    ((40.0, 12.0), (-2.13, -2.13), None),  # into the corner of pen fence and top fence
    ((50.0, 50.0), (2.13, 2.13), None),
    ((50.0, 50.0), (-2.13, 2.13), None),
    ((10.0, 12.0), (-2.13, -2.13), None),
]


@pytest.mark.parametrize("start, force, fence", DRIVES)
def test_a_dog_driven_at_a_fence_at_full_speed_stays_on_its_side(
    start: tuple[float, float], force: tuple[float, float], fence: tuple[int, float] | None
) -> None:
    scenario = BASE.with_overrides(**{"dogs.spawn": at(*start), "sheep.count": 1, "simulation.steps": 150})
    program = program_from_text(f"pair({force[0]!r}, {force[1]!r})", scenario)
    result = run(scenario, [program], 1)
    assert_fences_hold(result)
    tr = result.trajectories
    assert tr is not None
    speeds = np.hypot(*np.moveaxis(tr.dog_velocity[0, 1:, 0], -1, 0))
    assert speeds.max() <= scenario.dogs.v_max + 1e-9
    if fence is not None:
        axis, line = fence
        # It got there and pushed for most of the run: it rests against the fence, and the
        # contact zeroed the velocity component into it.
        assert abs(tr.dogs[0, -1, 0, axis] - line) == pytest.approx(CONTACT, abs=0.05)
        assert abs(tr.dog_velocity[0, -1, 0, axis]) < 1e-6
    if start[1] < P and force[1] == 0:
        assert ((tr.dogs[0, :, 0, 0] < P) == (start[0] < P)).all()


# Out of the pen downwards, right, up beside it, then left against the pen's fence.
ROUND_THE_PEN = (
    "pair(qif(dog_x, 25.0, qif(dog_y, 35.0, 0.0, 3.0), "
    "qif(dog_y, 35.0, qif(dog_y, 10.0, -3.0, 0.0), qif(dog_x, 35.0, 3.0, 0.0))), "
    "qif(dog_x, 25.0, qif(dog_y, 35.0, 3.0, 0.0), "
    "qif(dog_y, 35.0, qif(dog_y, 10.0, 0.0, -3.0), qif(dog_x, 35.0, 0.0, -3.0))))"
)


def random_programs(scenario: Scenario, count: int, rng: np.random.Generator) -> list[Program]:
    """Bang-bang controllers around random thresholds, a chaser of the nearest sheep,
    rand-dog, and one that presses the pen's fence from outside."""
    programs = [
        load_controller("rand-dog", scenario),
        program_from_text("pair(mul(sub(nfs_x, dog_x), 10.0), mul(sub(nfs_y, dog_y), 10.0))", scenario),
        program_from_text(ROUND_THE_PEN, scenario),
    ]
    while len(programs) < count:
        a, b = rng.uniform(0, W, 2).round(2)
        f = rng.choice([-3.0, -1.0, 1.0, 3.0], 4)
        programs.append(
            program_from_text(f"pair(qif(dog_x, {a}, {f[0]}, {f[1]}), qif(dog_y, {b}, {f[2]}, {f[3]}))", scenario)
        )
    return programs


def test_random_controllers_never_leave_the_field_nor_cross_the_pen_fence() -> None:
    rng = np.random.default_rng(5)
    result = run(BASE, random_programs(BASE, 12, rng), 96, seed=5)
    assert_fences_hold(result)
    # Not vacuous: the dogs pressed against every fence, the pen's from both sides, and
    # dogs pushed sheep against the field's fences (frame 0, the spawn, left out).
    tr = result.trajectories
    assert tr is not None
    x, y = tr.dogs[:, 1:, :, 0], tr.dogs[:, 1:, :, 1]
    beside_pen = y < P
    closest = [
        x.min(),
        W - x.max(),
        y.min(),
        H - y.max(),
        (P - x[beside_pen & (x < P)]).min(),
        (x[beside_pen & (x >= P)] - P).min(),
    ]
    assert max(closest) < CONTACT
    sheep = tr.sheep[:, 1:][tr.captured_at[:, None, :].repeat(tr.frames - 1, axis=1) < 0]
    assert np.minimum.reduce([sheep[:, 0], W - sheep[:, 0], sheep[:, 1], H - sheep[:, 1]]).min() < CONTACT
    three_dogs = BASE.with_overrides(**{"dogs.count": 3, "simulation.steps": 300})
    assert_fences_hold(run(three_dogs, [load_controller("rand-dog", three_dogs)], 8, seed=6))


def test_agents_spawned_inside_a_fence_are_pushed_back_to_their_side() -> None:
    # Sheep spawn within 0.05 of the right fence's line, deep inside its thickness, drifting
    # at up to 0.5 a step; dogs within 0.05 left of the pen's fence, driven at it at full
    # speed: none may come out on the far side.
    scenario = BASE.with_overrides(
        **{
            "sheep.spawn": {"x": [W - 0.05, W], "y": [10.0, 90.0]},
            "dogs.spawn": {"x": [P - 0.05, P], "y": [5.0, 20.0]},
            "dogs.count": 3,
            "simulation.steps": 20,
        }
    )
    result = run(scenario, [program_from_text("pair(3.0, 0.0)", scenario)], 6)
    assert_fences_hold(result)
    assert result.trajectories is not None
    assert (result.trajectories.dogs[:, :, :, 0] < P).all()


def test_sheep_and_dogs_pass_through_one_another() -> None:
    # Twenty sheep and a dog on one point, nearly still: no force acts at distance 0, so
    # only a collision between their circles (radius 0.1) could move them apart.
    scenario = BASE.with_overrides(
        **{"sheep.v_max": 1e-4, "sheep.spawn": at(60.0, 60.0), "dogs.spawn": at(60.0, 60.0), "simulation.steps": 10}
    )
    tr = run(scenario, [program_from_text("pair(0.0, 0.0)", scenario)], 1).trajectories
    assert tr is not None
    assert np.abs(tr.sheep - 60.0).max() < 1e-3 and np.abs(tr.dogs - 60.0).max() < 1e-12


def test_settings_that_would_let_agents_tunnel_are_refused() -> None:
    check_no_tunnelling(BASE)
    with pytest.raises(ScenarioError, match="substeps"):
        check_no_tunnelling(BASE.with_overrides(**{"pymunk.substeps": 1}))
    with pytest.raises(ScenarioError, match="substeps"):
        run_episodes(BASE.with_overrides(**{"dogs.v_max": 30.0}), load_controller("rand-dog", BASE), 1, engine="pymunk")


def herding(sheep_y: float, v_sheep: float, dog_y: float) -> Scenario:
    """One sheep at (12.5, sheep_y) below the pen's entrance, a dog that never moves at
    (12.5, dog_y); both more than d_f from every fence, so only the dog pushes the sheep."""
    return BASE.with_overrides(
        **{
            "sheep.count": 1,
            "sheep.v_max": v_sheep,
            "sheep.spawn": at(12.5, sheep_y),
            "dogs.spawn": at(12.5, dog_y),
            "simulation.steps": 40,
        }
    )


def test_a_sheep_pushed_into_the_pen_is_captured_at_the_frame_its_centre_enters() -> None:
    # The dog 10 below pushes with F_d (d_d^2/r^2 - 1) = 40, so the sheep goes straight up at
    # v_s = 1 a step: y = 30.5 - t, inside the pen (y < 25) after step 6, not before.
    scenario = herding(30.5, 1.0, 40.5)
    still = program_from_text("pair(0.0, 0.0)", scenario)
    for seed in range(3):
        result = run(scenario, [still], 1, seed=seed)
        tr = result.trajectories
        assert tr is not None
        assert tr.captured_at[0, 0] == 6 and result.captured[0] == 1
        assert tr.sheep[0, 5, 0, 1] == pytest.approx(25.5, abs=0.01)
        assert (tr.sheep[0, 6:, 0] == 0.0).all()  # at the pen's corner from then on
        kernel = run(scenario, [still], 1, seed=seed, engine="kernel").trajectories
        assert kernel is not None and kernel.captured_at[0, 0] == 6  # no fence on the way: the same path
        np.testing.assert_allclose(tr.sheep[0, :6], kernel.sheep[0, :6], atol=1e-9)


def test_a_sheep_touching_the_sensor_is_captured_only_once_its_centre_is_inside() -> None:
    # The sheep starts 0.055 below the pen, its circle (radius 0.1) already overlapping the
    # pen sensor, and creeps up at 0.01 a step: its centre enters during step 6.
    scenario = herding(25.055, 0.01, 35.055)
    still = program_from_text("pair(0.0, 0.0)", scenario)
    result = run(scenario, [still], 1)
    tr = result.trajectories
    assert tr is not None
    assert tr.captured_at[0, 0] == 6
    assert tr.sheep[0, 5, 0, 1] > P
    # Left there, nearly still and the dog out of reach, it touches the sensor for good and
    # is never captured.
    parked = herding(25.055, 1e-4, 90.0)
    parked_result = run(parked, [still], 1)
    assert parked_result.trajectories is not None
    assert parked_result.captured[0] == 0 and (parked_result.trajectories.captured_at == -1).all()
    assert (parked_result.trajectories.sheep[0, :, 0, 1] > P).all()
    assert parked_result.trajectories.sheep[0, -1, 0, 1] - P < BASE.pymunk.agent_radius


def test_trajectories_have_the_kernels_shapes_and_agree_with_the_counts() -> None:
    program = load_controller("simple-dog", BASE)
    result = run(BASE, [program], 4, seed=2)
    kernel = run(BASE, [program], 4, seed=2, engine="kernel")
    tr, ktr = result.trajectories, kernel.trajectories
    assert tr is not None and ktr is not None
    assert result.engine == "pymunk" and (result.flocks == BASE.sheep.count).all()
    for ours, theirs in (
        (tr.sheep, ktr.sheep),
        (tr.dogs, ktr.dogs),
        (tr.dog_velocity, ktr.dog_velocity),
        (tr.captured_at, ktr.captured_at),
    ):
        assert ours.shape == theirs.shape and ours.dtype == theirs.dtype
    assert tr.frames == BASE.simulation.steps + 1
    assert result.captured.sum() > 0
    for e in range(4):
        assert tr.captured_count(e)[-1] == result.captured[e]
        assert tr.captured_count(e)[0] == 0
        for s in np.flatnonzero(tr.captured_at[e] >= 0):
            assert (tr.sheep[e, tr.captured_at[e, s] :, s] == 0.0).all()  # the pen's corner
            assert not (tr.sheep[e, tr.captured_at[e, s] - 1, s] < P).all()  # outside the frame before
    unrecorded = run_episodes(BASE, program, 4, seed=2, engine="pymunk")
    assert unrecorded.trajectories is None
    np.testing.assert_array_equal(unrecorded.captured, result.captured)


def test_the_same_seed_gives_the_same_episode() -> None:
    programs = [load_controller("rand-dog", BASE), load_controller("simple-dog", BASE)]
    first, second = run(BASE, programs, 4, seed=9), run(BASE, programs, 4, seed=9)
    assert first.trajectories is not None and second.trajectories is not None
    np.testing.assert_array_equal(first.captured, second.captured)
    np.testing.assert_array_equal(first.trajectories.sheep, second.trajectories.sheep)
    np.testing.assert_array_equal(first.trajectories.dogs, second.trajectories.dogs)
    other = run(BASE, programs, 4, seed=10)
    assert other.trajectories is not None
    assert not np.array_equal(other.trajectories.sheep[:, 0], first.trajectories.sheep[:, 0])


@pytest.mark.parametrize("dogs", [1, 3])
def test_the_start_is_the_kernels_start(dogs: int) -> None:
    scenario = BASE.with_overrides(**{"dogs.count": dogs, "simulation.steps": 5})
    program = load_controller("rand-dog", scenario)
    ours, kernel = (
        run(scenario, [program], 6, seed=4).trajectories,
        run(scenario, [program], 6, seed=4, engine="kernel").trajectories,
    )
    assert ours is not None and kernel is not None
    for track, kernel_track in (
        (ours.sheep, kernel.sheep),
        (ours.dogs, kernel.dogs),
        (ours.dog_velocity, kernel.dog_velocity),
    ):
        np.testing.assert_array_equal(track[:, 0], kernel_track[:, 0])


@pytest.mark.slow
def test_simple_dog_captures_as_many_sheep_as_in_the_kernel() -> None:
    # The one documented departure: pymunk's fence contact instead of the paper's reset rule
    # costs simple-dog 0.004 to 0.012 of captured fraction (docs/world.md#the-pymunk-engine). The issue bounds the
    # difference at 0.04. With 500 pymunk and 10,000 kernel episodes its standard error is
    # about 0.011, so a correct engine stays inside the bound by over 2.5 standard errors,
    # while a broken capture, sensor or fence moves the mean by far more. (Pairing the starts
    # does not help: the two engines' episodes from one start correlate at about 0.2.)
    program = load_controller("simple-dog", BASE)
    pymunk = run_episodes(BASE, program, 500, seed=21, engine="pymunk")
    kernel = run_episodes(BASE, program, 10_000, seed=21, engine="kernel")
    assert abs(pymunk.mean - kernel.mean) < 0.04, (pymunk.mean, pymunk.sem, kernel.mean, kernel.sem)
