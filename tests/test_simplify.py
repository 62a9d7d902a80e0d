"""The exact simplifier: each rule, the traps a naive rule falls into, random trees, and
episodes run with the original and the simplified program."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
from helpers import SCENARIOS, make_scenario
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from shepherd_pymunk.analysis.ranges import feature_ranges
from shepherd_pymunk.analysis.simplify import simplify, verify
from shepherd_pymunk.controllers.loading import program_from_text, rand_dog_text, simple_dog_text
from shepherd_pymunk.controllers.program import NOISE, evaluate
from shepherd_pymunk.scenario.features import feature_index
from shepherd_pymunk.scenario.loading import load_scenario
from shepherd_pymunk.scenario.schema import Scenario

ONE_DOG = Scenario()
THREE_DOGS = load_scenario(SCENARIOS / "paper" / "three_dogs.yaml")
REPRODUCTION = Path(__file__).resolve().parent.parent / "docs" / "reproduction"


def simplified_x(force_x: str, scenario: Scenario = ONE_DOG) -> str:
    """The simplified force x of `pair(force_x, dog_y)`."""
    text = simplify(f"pair({force_x}, dog_y)", scenario).text
    assert text.startswith("pair(") and text.endswith(", dog_y)")
    return text[len("pair(") : -len(", dog_y)")]


INF_X = "mul(dog_x, 1e+308)"  # finite for dog_x <= 1, +inf beyond: may be infinite
NAN_X = f"sub({INF_X}, {INF_X})"  # inf - inf: may be NaN


@pytest.mark.parametrize(
    "original, expected",
    [
        # constant folding with the evaluator's arithmetic
        ("add(1.5, 2.25)", "3.75"),
        ("div(3.0, 0.0)", "1.0"),  # protected division
        ("div(0.0, 0.0)", "1.0"),
        ("div(0.0, -0.0)", "1.0"),
        ("neg(0.0)", "-0.0"),
        ("add(-0.0, -0.0)", "-0.0"),
        ("add(-0.0, 0.0)", "0.0"),
        ("mul(-1.0, 0.0)", "-0.0"),
        (
            "qif(dog_x, 50.0, mul(1e+200, 1e+200), nfs_x)",
            "qif(dog_x, 50.0, mul(1e+200, 1e+200), nfs_x)",
        ),  # no +inf constant
        ("qif(mul(1e+200, 1e+200), dog_x, nfs_x, nfs_y)", "nfs_y"),
        ("qif(sub(mul(1e+200, 1e+200), mul(1e+200, 1e+200)), 1.0, nfs_x, nfs_y)", "nfs_y"),  # NaN: d
        # identities
        ("neg(neg(dog_x))", "dog_x"),
        ("sub(dog_x, dog_x)", "0.0"),
        ("add(neg(dog_y), dog_y)", "0.0"),
        ("mul(dog_x, 1.0)", "dog_x"),
        ("mul(-1.0, dog_x)", "neg(dog_x)"),
        ("div(dog_x, 1.0)", "dog_x"),
        ("div(dog_x, -1.0)", "neg(dog_x)"),
        ("div(nfs_y, nfs_y)", "1.0"),  # 0 / 0 is 1 too
        ("add(dog_x, 0.0)", "dog_x"),  # features are never -0.0
        ("add(neg(dog_x), -0.0)", "neg(dog_x)"),
        ("sub(dog_x, 0.0)", "dog_x"),
        ("sub(-0.0, dog_x)", "neg(dog_x)"),
        ("add(dog_x, neg(nfs_x))", "sub(dog_x, nfs_x)"),
        ("sub(dog_x, neg(nfs_x))", "add(dog_x, nfs_x)"),
        ("mul(neg(dog_x), neg(nfs_x))", "mul(dog_x, nfs_x)"),
        ("neg(mul(2.5, dog_x))", "mul(-2.5, dog_x)"),
        ("mul(dog_x, 0.0)", "0.0"),  # dog_x >= +0.0 and finite
        ("mul(neg(dog_x), 0.0)", "-0.0"),  # -dog_x has its sign bit set
        ("add(neg(dog_x), 0.0)", "sub(0.0, dog_x)"),  # -x + y is y - x; not neg(dog_x), which may be -0.0
        ("qif(dog_x, dog_x, nfs_x, nfs_y)", "nfs_x"),
        ("qif(dog_y, nfs_y, nfs_x, nfs_x)", "nfs_x"),
        # branches no reachable input takes
        ("qif(dog_x, -5.0, nfs_x, nfs_y)", "nfs_y"),
        ("qif(dog_x, 100.5, nfs_x, nfs_y)", "nfs_x"),
        ("qif(dog_x, 25.0, qif(dog_x, 30.0, nfs_x, nfs_y), dog_y)", "qif(dog_x, 25.0, nfs_x, dog_y)"),
        ("qif(dog_x, 25.0, dog_y, qif(dog_x, 25.0, nfs_x, nfs_y))", "qif(dog_x, 25.0, dog_y, nfs_y)"),
        ("qif(dog_x, 25.0, dog_y, qif(dog_x, 20.0, nfs_x, nfs_y))", "qif(dog_x, 25.0, dog_y, nfs_y)"),
        ("qif(dog_x, nfs_x, qif(dog_x, nfs_x, dog_y, nfs_y), 1.0)", "qif(dog_x, nfs_x, dog_y, 1.0)"),
        ("qif(dog_x, nfs_x, 1.0, qif(nfs_x, dog_x, dog_y, nfs_y))", "qif(dog_x, nfs_x, 1.0, dog_y)"),
        ("qif(div(dog_x, sub(add(nfs_x, nfs_y), nfs_y)), -5.0, nfs_x, nfs_y)", "nfs_y"),  # x + y - y >= 0
        # offsets from a common base: (x - 1.5) + 9.25 is x + 7.75, give or take two roundings
        ("qif(dog_x, sub(add(dog_x, -1.5), -9.25), nfs_x, nfs_y)", "nfs_x"),
        ("qif(add(dog_x, 3.0), add(sub(dog_x, -2.0), 1.5), nfs_x, nfs_y)", "nfs_x"),
        ("qif(sub(add(dog_x, nfs_x), 9.0), sub(add(dog_x, nfs_x), 8.5), nfs_x, nfs_y)", "nfs_x"),
        ("qif(add(dog_x, nfs_x), sub(dog_x, 1.0), nfs_x, nfs_y)", "nfs_y"),  # x + nfs_x >= x > x - 1
        (
            "qif(add(dog_x, nfs_x), add(dog_x, 1.0), nfs_x, nfs_y)",  # nfs_x may be above or below 1
            "qif(add(dog_x, nfs_x), add(dog_x, 1.0), nfs_x, nfs_y)",
        ),
        ("qif(dog_x, sub(dog_x, 8.0), nfs_x, nfs_y)", "nfs_y"),  # x > x - 8
        ("qif(add(dog_x, 3.0), add(sub(dog_x, -2.0), 0.5), nfs_x, nfs_y)", "nfs_y"),  # x + 3 > x + 2.5
        ("qif(sub(add(dog_x, nfs_x), 8.5), sub(add(dog_x, nfs_x), 9.0), nfs_x, nfs_y)", "nfs_y"),
        ("qif(sub(sub(dog_x, 16.25), dog_x), -16.5, nfs_x, nfs_y)", "nfs_y"),  # (x - 16.25) - x is near -16.25
        ("qif(sub(sub(dog_x, 16.25), dog_x), -16.0, nfs_x, nfs_y)", "nfs_x"),
    ],
)
def test_rule(original: str, expected: str) -> None:
    assert simplified_x(original) == expected


@pytest.mark.parametrize(
    "trap, naive",
    [
        ("add(mul(dog_x, -2.0), 0.0)", "mul(dog_x, -2.0)"),  # -0.0 + 0.0 is +0.0, not -0.0
        ("sub(0.0, dog_x)", "neg(dog_x)"),  # 0.0 - 0.0 is +0.0, neg(0.0) is -0.0
        ("sub(neg(dog_x), -0.0)", "neg(dog_x)"),  # -0.0 - -0.0 is +0.0
        (f"sub({INF_X}, {INF_X})", "0.0"),  # inf - inf is NaN
        (f"div({INF_X}, {INF_X})", "1.0"),  # inf / inf is NaN
        (f"qif({NAN_X}, {NAN_X}, nfs_x, nfs_y)", "nfs_x"),  # NaN <= NaN is false
        ("mul(sub(dog_x, nfs_x), 0.0)", "0.0"),  # -0.0 or +0.0: either sign
        (f"mul({INF_X}, 0.0)", "0.0"),  # inf * 0 is NaN
        ("neg(sub(dog_x, nfs_x))", "sub(nfs_x, dog_x)"),  # -(0.0) is -0.0 but nfs_x - dog_x is +0.0
        ("qif(dog_x, 100.0, nfs_x, nfs_y)", "nfs_x"),  # a spawn draw may round a few ulps past the field
        (f"add(1.0, {NAN_X})", "1.0"),
    ],
)
def test_trap_is_left_alone(trap: str, naive: str) -> None:
    result = simplified_x(trap)
    assert result != naive
    for dog_x, nfs_x in ((0.0, 0.0), (0.5, 0.5), (2.0, 2.0), (100.0, 3.0)):
        point = {"dog_x": dog_x, "dog_y": 1.0, "nfs_x": nfs_x, "nfs_y": 1.0}
        assert force(f"pair({result}, 0.0)", ONE_DOG, point, 0) == force(f"pair({trap}, 0.0)", ONE_DOG, point, 0)


# x <= (x + 1) - (1 - 1e-15) holds in real numbers, and not in doubles: for x near 64, x + 1
# rounds by up to 7e-15.
ROUNDING_TRAP = "qif(dog_x, sub(add(dog_x, 1.0), 0.999999999999999), nfs_x, nfs_y)"
# and (x + 1) - (1 - 1e-15) > x holds in real numbers, and not in doubles at the same x
STRICT_ROUNDING_TRAP = "qif(sub(add(dog_x, 1.0), 0.999999999999999), dog_x, nfs_x, nfs_y)"


@pytest.mark.parametrize(
    "original",
    [
        ROUNDING_TRAP,
        STRICT_ROUNDING_TRAP,
        "qif(add(dog_x, 3.0), add(sub(dog_x, -2.0), 1.0), nfs_x, nfs_y)",
        "qif(add(sub(dog_x, -2.0), 1.0), add(dog_x, 3.0), nfs_x, nfs_y)",
    ],
    ids=["within the rounding", "above within the rounding", "zero offset", "zero offset above"],
)
def test_an_offset_within_the_rounding_error_decides_nothing(original: str) -> None:
    assert simplified_x(original) == original


def test_the_rounding_trap_is_real() -> None:
    point = {"dog_x": 63.69616873214543, "dog_y": 1.0, "nfs_x": 2.0, "nfs_y": 3.0}
    for trap, taken in ((ROUNDING_TRAP, "nfs_y"), (STRICT_ROUNDING_TRAP, "nfs_x")):
        assert force(f"pair({trap}, 0.0)", ONE_DOG, point, 0) == force(f"pair({taken}, 0.0)", ONE_DOG, point, 0)


def chain(base: str, steps: list[tuple[str, float]]) -> str:
    """`base` with each (add or sub, constant) applied in turn."""
    for op, constant in steps:
        base = f"{op}({base}, {constant!r})"
    return base


STEPS = st.lists(
    st.tuples(
        st.sampled_from(["add", "sub"]),
        st.one_of(st.floats(-200, 200), st.sampled_from([1.0, 0.999999999999999, 1e-13, -1e-13])),
    ),
    max_size=4,
)


def apply_chain(values: np.ndarray, steps: list[tuple[str, float]]) -> np.ndarray:
    """`chain` evaluated in doubles on every value at once."""
    for op, constant in steps:
        values = values + constant if op == "add" else values - constant
    return values


@settings(max_examples=300, deadline=None)
@given(left=STEPS, right=STEPS)
def test_a_comparison_decided_by_offsets_holds_on_every_input(
    left: list[tuple[str, float]], right: list[tuple[str, float]]
) -> None:
    scenario = load_scenario(SCENARIOS / "one_dog.yaml")  # relative features: steer_x is negative too
    found = feature_ranges(scenario)["steer_x"]
    text = f"pair(qif({chain('steer_x', left)}, {chain('steer_x', right)}, nfs_x, nfs_y), 0.0)"
    result = simplify(text, scenario).text
    if "qif" in result:
        return  # undecided: the random-tree test checks that it keeps the force
    x = np.concatenate([[found.lo, found.hi, 0.0], np.random.default_rng(0).uniform(found.lo, found.hi, 100_000)])
    holds = apply_chain(x, left) <= apply_chain(x, right)
    assert holds.all() if result.startswith("pair(nfs_x") else not holds.any(), text


def test_a_force_that_is_never_finite_is_zero() -> None:
    assert (
        simplify("pair(mul(1e+200, 1e+200), sub(mul(1e+200, 1e+200), mul(1e+200, 1e+200)))", ONE_DOG).text
        == "pair(0.0, 0.0)"
    )


@pytest.mark.parametrize(
    "original, expected",
    [
        (f"sub({NOISE}, {NOISE})", f"sub({NOISE}, {NOISE})"),  # two draws, not one value
        (f"qif({NOISE}, {NOISE}, dog_x, dog_y)", f"qif({NOISE}, {NOISE}, dog_x, dog_y)"),
        (f"mul({NOISE}, 0.0)", f"mul({NOISE}, 0.0)"),  # the draw must still happen
        (f"qif({NOISE}, 5.0, dog_x, {NOISE})", f"qif({NOISE}, 5.0, dog_x, 0.0)"),  # d is never evaluated
        (f"qif(dog_x, -1.0, {NOISE}, neg(neg({NOISE})))", NOISE),
        (f"add(neg({NOISE}), {NOISE})", f"add(neg({NOISE}), {NOISE})"),  # not reordered past a draw
    ],
)
def test_noise_is_never_dropped_duplicated_or_reordered(original: str, expected: str) -> None:
    assert simplified_x(original) == expected


def test_steering_point_ranges_reach_beyond_the_field() -> None:
    assert simplified_x("qif(steer_x, -10.5, nfs_x, nfs_y)", THREE_DOGS) == "nfs_y"
    assert simplified_x("qif(steer_x, -9.0, nfs_x, nfs_y)", THREE_DOGS) == "qif(steer_x, -9.0, nfs_x, nfs_y)"


def test_features_read_and_never_read() -> None:
    result = simplify("pair(add(nfs_x, sub(dog_y, dog_y)), qif(dog_x, -1.0, nfs_y, 2.0))", ONE_DOG)
    assert result.text == "pair(nfs_x, 2.0)"
    assert (result.size_before, result.size_after) == (11, 3)
    assert result.features_read == ("nfs_x",)
    assert result.features_unread == ("dog_x", "dog_y", "nfs_y")


# Random trees over all six functions, with the constants where naive rules go wrong.
CONSTANTS = st.one_of(
    st.sampled_from([0.0, -0.0, 1.0, -1.0, 0.5, 25.0, 100.0, 1e308, -1e308, 1e-308, 5e-324]),
    st.floats(allow_nan=False, allow_infinity=False),
)


def trees(features: list[str], noise: bool) -> st.SearchStrategy[str]:
    leaves = st.one_of(st.sampled_from(features + [NOISE] * noise), CONSTANTS.map(repr))

    def functions(inner: st.SearchStrategy[str]) -> st.SearchStrategy[str]:
        return st.one_of(
            st.tuples(st.sampled_from(["add", "sub", "mul", "div"]), inner, inner).map(
                lambda t: f"{t[0]}({t[1]}, {t[2]})"
            ),
            inner.map(lambda a: f"neg({a})"),
            st.tuples(inner, inner, inner, inner).map(lambda t: f"qif({', '.join(t)})"),
            inner.map(lambda a: f"sub({a}, {a})"),  # the same subtree twice: the identities' food
            st.tuples(inner, inner).map(lambda t: f"qif({t[0]}, {t[0]}, {t[1]}, {t[0]})"),
        )

    return st.recursive(leaves, functions, max_leaves=40)


def programs(scenario: Scenario, noise: bool = False) -> st.SearchStrategy[str]:
    tree = trees(scenario.feature_names(), noise)
    return st.tuples(tree, tree).map(lambda t: f"pair({t[0]}, {t[1]})")


def inputs(scenario: Scenario) -> st.SearchStrategy[dict[str, float]]:
    """Feature values the world can produce: in range, never -0.0, ends included."""
    values = {}
    for name, found in feature_ranges(scenario).items():
        lo, hi = max(found.lo, -1e9), found.hi
        exact = [lo, hi, 0.0, 1.0, 25.0, 100.0] if lo <= 0.0 else [lo, hi]
        values[name] = st.one_of(st.sampled_from([v for v in exact if lo <= v <= hi]), st.floats(lo, hi)).map(
            lambda v: v + 0.0
        )  # -0.0 + 0.0 is +0.0
    return st.fixed_dictionaries(values)


def force(text: str, scenario: Scenario, features: dict[str, float], seed: int) -> tuple[str, str, int]:
    """The force as the engines take it (non-finite is 0), exactly, and the stream's state after."""
    program = program_from_text(text, scenario)
    layout = np.zeros(32)
    for name, index in feature_index(scenario).items():
        layout[index] = features[name]
    state = np.array([seed], dtype=np.uint64)
    fx, fy = evaluate(program.code, program.code_args, layout, np.zeros(program.stack_size), state)
    as_engine = [(v if math.isfinite(v) else 0.0).hex() for v in (fx, fy)]
    return as_engine[0], as_engine[1], int(state[0])


@pytest.mark.parametrize(
    "scenario, noise",
    [(ONE_DOG, False), (THREE_DOGS, False), (ONE_DOG, True)],
    ids=["one dog", "three dogs", "with noise"],
)
def test_random_trees_give_the_same_force_bit_for_bit(scenario: Scenario, noise: bool) -> None:
    @settings(max_examples=300, deadline=None, suppress_health_check=[HealthCheck.too_slow])
    @given(
        text=programs(scenario, noise),
        points=st.lists(inputs(scenario), min_size=1, max_size=8),
        seed=st.integers(0, 2**63),
    )
    def check(text: str, points: list[dict[str, float]], seed: int) -> None:
        result = simplify(text, scenario)
        assert result.size_after <= result.size_before
        assert simplify(result.text, scenario).text == result.text, "simplifying again changes nothing"
        for features in points:
            assert force(result.text, scenario, features, seed) == force(text, scenario, features, seed), text

    check()


def reproduction(name: str) -> tuple[Scenario, str]:
    # The programs were evolved in the paper's worlds (scenarios/paper/), not the improved search's.
    scenario = THREE_DOGS if name.startswith("three_dogs") else load_scenario(SCENARIOS / "paper" / "one_dog.yaml")
    return scenario, (REPRODUCTION / f"{name}_best.txt").read_text(encoding="utf-8")


NAMES = ["one_dog", "one_dog_four_functions", "three_dogs", "three_dogs_four_functions"]


# Nodes before and after, as measured when the simplifier was written: none may grow.
EVOLVED_SIZES = {
    "one_dog": (184, 139),
    "one_dog_four_functions": (103, 55),
    "three_dogs": (52, 51),
    "three_dogs_four_functions": (325, 321),
}


@pytest.mark.parametrize("name", NAMES)
def test_evolved_programs_shrink(name: str) -> None:
    scenario, text = reproduction(name)
    result = simplify(text, scenario)
    before, after = EVOLVED_SIZES[name]
    assert result.size_before == before and result.size_after <= after


@pytest.mark.slow
@pytest.mark.parametrize("name", NAMES)
def test_evolved_programs_verify_on_two_thousand_episodes(name: str, compiled: None) -> None:
    # explain checks on 10,000 by default; the random-tree tests cover the breadth of inputs.
    scenario, text = reproduction(name)
    check = verify(scenario, text, simplify(text, scenario).text, episodes=2_000, seed=1)
    assert check.identical and check.episodes == 2_000, check.describe()


@pytest.mark.parametrize("text", [simple_dog_text(ONE_DOG), rand_dog_text()], ids=["simple-dog", "rand-dog"])
def test_baselines_verify(text: str, compiled: None) -> None:
    result = simplify(text, ONE_DOG)
    if NOISE in text:
        assert result.text == text, "nothing to gain, and nothing may move"
    check = verify(ONE_DOG, text, result.text, episodes=500, seed=3)
    assert check.identical, check.describe()


def test_a_changed_program_fails_verification(compiled: None) -> None:
    check = verify(ONE_DOG, simple_dog_text(ONE_DOG), "pair(nfs_x, 0.5)", episodes=20, seed=0)
    assert not check.identical and check.mismatched > 0 and "FAILED" in check.describe()


SHORT = ONE_DOG.with_overrides(**{"simulation.steps": 60})
SHORT_THREE = THREE_DOGS.with_overrides(**{"simulation.steps": 60})


@pytest.mark.parametrize("scenario", [SHORT, SHORT_THREE], ids=["one dog", "three dogs"])
def test_random_trees_verify_on_episodes(scenario: Scenario, compiled: None) -> None:
    @settings(max_examples=15, deadline=None, suppress_health_check=[HealthCheck.too_slow])
    @given(text=programs(scenario, noise=True))
    def check(text: str) -> None:
        result = verify(scenario, text, simplify(text, scenario).text, episodes=40, seed=5)
        assert result.identical, (text, result.describe())

    check()


def test_feature_ranges_of_the_rank_and_the_relative_frame() -> None:
    """The simplifier's bounds cover what the features can be with these options."""
    scenario = make_scenario(
        dogs={"count": 3},
        features=["position", "other_dogs", "nearest_free_sheep", "steering_point", "rank"],
        feature_frame="relative",
    )
    ranges = feature_ranges(scenario)
    assert (ranges["dog_rank"].lo, ranges["dog_rank"].hi) == (0.0, 2.0)
    assert ranges["nfs_x"].lo <= -100.0 and ranges["nfs_x"].hi >= 100.0 and ranges["dog_x"].lo == 0.0
    assert ranges["steer_y"].lo <= -110.0 and ranges["steer_y"].hi >= 110.0
    # a branch taken only when the sheep is left of the dog must survive in the relative frame
    kept = simplify("pair(qif(nfs_x, 0.0, 1.0, 2.0), 0.0)", scenario)
    assert kept.text == "pair(qif(nfs_x, 0.0, 1.0, 2.0), 0.0)"
