"""Program encoding and evaluation: operator semantics, the text parser's errors, and
property tests of parse-then-evaluate against a plain-Python reference evaluator."""

from __future__ import annotations

import math

import numpy as np
import pytest
from helpers import MULTI_DOG, make_scenario, rng
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from shepherd_pymunk.controllers.loading import program_from_text
from shepherd_pymunk.controllers.program import (
    FUNCTION_OPCODES,
    NOISE_HALF_WIDTH,
    Program,
    ProgramError,
    evaluate,
    parse_program,
)
from shepherd_pymunk.scenario.features import all_feature_names, feature_index
from shepherd_pymunk.scenario.schema import Scenario
from shepherd_pymunk.world.rng import next_u64

pytestmark = pytest.mark.usefixtures("compiled")  # every test here runs compiled code

#: The one-dog layout (all groups are computed; the default scenario enables four).
LAYOUT = all_feature_names(1)  # dog_x, dog_y, nfs_x, nfs_y, com_x, com_y, steer_x, steer_y
INDEX = feature_index(Scenario())
FEATURES = np.array([1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0])

Tree = float | str | tuple


def run(
    text: str,
    features: np.ndarray = FEATURES,
    index: dict[str, int] = INDEX,
    seed: int = 1,
) -> tuple[float, float]:
    """Parse `text` and evaluate it once on `features` with the compiled evaluator."""
    program = parse_program(text, index)
    stack = np.empty(program.stack_size)
    return evaluate(program.code, program.code_args, features, stack, rng(seed))


# --- operator semantics, by hand ---


@pytest.mark.parametrize(
    ("text", "expected"),
    [
        ("pair(add(2.5, 4.0), mul(3.0, -2.0))", (6.5, -6.0)),
        ("pair(sub(5.0, 3.0), neg(4.0))", (2.0, -4.0)),  # sub(a, b) = a - b, not b - a
        ("pair(sub(dog_x, nfs_x), sub(nfs_y, dog_y))", (1.0 - 3.0, 4.0 - 2.0)),
        ("pair(neg(neg(-7.0)), neg(sub(1.0, 9.0)))", (-7.0, 8.0)),
        ("pair(div(6.0, 3.0), div(3.0, 6.0))", (2.0, 0.5)),  # div(a, b) = a / b
        ("pair(div(3.0, 0.0), div(0.0, 0.0))", (1.0, 1.0)),  # protected: divisor 0 gives 1
        ("pair(div(5.0, -0.0), div(dog_x, sub(nfs_x, 3.0)))", (1.0, 1.0)),  # -0.0 and a computed 0
        ("pair(qif(1.0, 2.0, 10.0, 20.0), qif(2.0, 1.0, 10.0, 20.0))", (10.0, 20.0)),  # c if a <= b else d
        ("pair(qif(2.0, 2.0, 10.0, 20.0), qif(dog_y, dog_x, 10.0, 20.0))", (10.0, 20.0)),  # equal: c
        ("pair(nfs_x, dog_y)", (3.0, 2.0)),  # features read by index, output order (x, y)
        ("pair(nfs_y, dog_x)", (4.0, 1.0)),
        ("pair(  add( dog_x ,nfs_y ) ,\n 1e1 )", (5.0, 10.0)),  # whitespace and exponents
    ],
)
def test_operators(text: str, expected: tuple[float, float]) -> None:
    assert run(text) == pytest.approx(expected, rel=1e-15)


@pytest.mark.parametrize(
    "features",
    [
        np.array([math.nan, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0]),  # a <= b with a NaN
        np.array([1.0, math.nan, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0]),  # a <= b with b NaN
    ],
)
def test_qif_with_nan_takes_the_else_branch(features: np.ndarray) -> None:
    fx, fy = run("pair(qif(dog_x, dog_y, 10.0, 20.0), qif(dog_y, dog_x, 10.0, 20.0))", features)
    assert (fx, fy) == (20.0, 20.0)


def test_non_finite_results_come_through() -> None:
    fx, fy = run("pair(mul(1e308, 1e308), sub(mul(1e308, 1e308), mul(1e308, 1e308)))")
    assert fx == math.inf and math.isnan(fy)


def test_multi_dog_features_by_index() -> None:
    scenario = make_scenario(**MULTI_DOG)
    index = feature_index(scenario)
    features = np.arange(12, dtype=np.float64) * 10.0
    layout = all_feature_names(3)
    for name in scenario.feature_names():
        assert run(f"pair({name}, 0.0)", features, index)[0] == features[layout.index(name)]


def test_noise_leaf_draws_uniform_from_the_stream() -> None:
    draws = np.array([run("pair(uniform_noise, uniform_noise)", seed=seed) for seed in range(300)])
    assert (draws >= -NOISE_HALF_WIDTH).all() and (draws < NOISE_HALF_WIDTH).all()
    assert draws.min() < -0.45 and draws.max() > 0.45  # spread over the whole interval
    assert (draws[:, 0] != draws[:, 1]).all()  # each read is a fresh draw
    assert run("pair(uniform_noise, 0.0)", seed=7) == run("pair(uniform_noise, 0.0)", seed=7)


def test_program_from_text_uses_the_scenario_layout() -> None:
    program = program_from_text("pair(com_x, steer_y)", make_scenario(**MULTI_DOG))
    features = np.arange(12, dtype=np.float64)
    layout = all_feature_names(3)
    stack = np.empty(program.stack_size)
    assert evaluate(program.code, program.code_args, features, stack, rng(0)) == (
        layout.index("com_x"),
        layout.index("steer_y"),
    )


# --- parser errors: each a ProgramError with one line ---


@pytest.mark.parametrize(
    ("text", "fragment"),
    [
        ("pair(smell, 1.0)", "unknown name 'smell'"),
        ("pair(com_x, 1.0)", "unknown name 'com_x'"),  # a feature this scenario does not enable
        ("pair(other1_x, 1.0)", "unknown name 'other1_x'"),
        ("pair(add(1.0), 2.0)", "'add' takes 2 arguments, got 1"),
        ("pair(add(1.0, 2.0, 3.0), 2.0)", "'add' takes 2 arguments, got more"),
        ("pair(qif(1.0, 2.0, 3.0), 2.0)", "'qif' takes 4 arguments, got 3"),
        ("pair(1.0)", "'pair' takes 2 arguments, got 1"),
        ("pair(1.0, 2.0, 3.0)", "'pair' takes 2 arguments, got more"),
        ("pair(neg(1.0, 2.0), 2.0)", "'neg' takes 1 argument"),
        ("pair(neg(), 2.0)", "'neg' takes 1 argument"),  # zero arguments name the function too
        ("pair(add(), 2.0)", "'add' takes 2 arguments"),
        ("pair(1e999, 1.0)", "not finite"),
        ("pair(1.2.3, 1.0)", "'.3'"),
        ("pair(1.0, $)", "unexpected character '$'"),
        ("add(1.0, 2.0)", "the root must be 'pair(force_x, force_y)'"),
        ("dog_x", "the root must be 'pair(force_x, force_y)'"),
        ("1.5", "the root must be 'pair(force_x, force_y)'"),  # a bare constant is no controller
        ("(1.0, 2.0)", "unexpected '('"),
        ("pair(pair(1.0, 2.0), 1.0)", "'pair' may only be the root"),
        ("pair(1.0, 2.0) 3.0", "unexpected '3.0' after the end of the program"),
        ("pair(1.0, 2.0))", "unexpected ')' after the end"),
        ("pair(1.0, 2.0", "expected ')'"),
        ("pair 1.0, 2.0", "expected '('"),
        ("", "the program is empty"),
        ("  \n\t ", "the program is empty"),
    ],
)
def test_parser_errors(text: str, fragment: str) -> None:
    with pytest.raises(ProgramError) as caught:
        parse_program(text, INDEX)
    message = str(caught.value)
    assert fragment in message, message
    assert "\n" not in message and message.strip() == message


@pytest.mark.parametrize("depth", [450, 700, 5000])  # too deep to compile, then too deep to read
@pytest.mark.parametrize("function", ["neg(", "add(1.0, "])
def test_deep_nesting_is_a_program_error_not_a_crash(depth: int, function: str) -> None:
    """A program file nested far deeper than any evolved tree is bad input, not a RecursionError."""
    text = "pair(" + function * depth + "1.0" + ")" * depth + ", 1.0)"
    expected = (-1.0 if depth % 2 else 1.0) if function == "neg(" else 1.0 + depth
    try:
        program = parse_program(text, INDEX)
    except ProgramError as error:
        assert "\n" not in str(error)
    else:  # accepting it is fine too, if it evaluates correctly
        stack = np.empty(program.stack_size)
        assert evaluate(program.code, program.code_args, FEATURES, stack, rng(0)) == (expected, 1.0)


# --- properties: text round-trip and stack size ---

ARITY = {name: arity for name, (_, arity) in FUNCTION_OPCODES.items()}
constants = st.floats(allow_nan=False, allow_infinity=False) | st.sampled_from([0.0, -0.0, 1.0, -1.0])
leaves = constants | st.sampled_from(sorted(INDEX))


def extend(children: st.SearchStrategy) -> st.SearchStrategy:
    """One function node over `children` subtrees."""
    return st.sampled_from(sorted(ARITY)).flatmap(lambda name: st.tuples(st.just(name), *[children] * ARITY[name]))


subtrees = st.recursive(leaves, extend, max_leaves=40)


def render(tree: Tree, comma: str) -> str:
    """The program text of a subtree, constants written with repr (exact round trip)."""
    if isinstance(tree, float):
        return repr(tree)
    if isinstance(tree, str):
        return tree
    name, *children = tree
    return f"{name}({comma.join(render(child, comma) for child in children)})"


def reference(tree: Tree, features: np.ndarray) -> float:
    """The semantics of docs/world.md#genetic-program in plain Python: protected div, qif = c if a <= b else d."""
    if isinstance(tree, float):
        return tree
    if isinstance(tree, str):
        return float(features[INDEX[tree]])
    name, *children = tree
    values = [reference(child, features) for child in children]
    if name == "qif":
        a, b, c, d = values
        return c if a <= b else d
    if name == "neg":
        return -values[0]
    a, b = values
    if name == "add":
        return a + b
    if name == "sub":
        return a - b
    if name == "mul":
        return a * b
    return 1.0 if b == 0.0 else a / b


def deepest_stack(tree: Tree) -> int:
    """The most values a postfix evaluation holds at once, qif evaluating only one branch."""
    if not isinstance(tree, tuple):
        return 1
    name, *children = tree
    if name == "qif":  # a and b are popped before the branch taken is evaluated
        a, b, c, d = children
        return max(deepest_stack(a), 1 + deepest_stack(b), deepest_stack(c), deepest_stack(d))
    # children are evaluated first to last: child i sits on top of i values
    return max(index + deepest_stack(child) for index, child in enumerate(children))


def same(a: float, b: float) -> bool:
    """Equal, NaN equal to NaN."""
    return (math.isnan(a) and math.isnan(b)) or a == b


@settings(max_examples=150, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(
    tree_x=subtrees,
    tree_y=subtrees,
    comma=st.sampled_from([",", ", ", " ,\n  "]),
    features=st.lists(st.floats(allow_infinity=False) | st.sampled_from([0.0, 1.0]), min_size=8, max_size=8),
)
def test_text_round_trip_evaluates_like_the_reference(
    tree_x: Tree, tree_y: Tree, comma: str, features: list[float]
) -> None:
    values = np.array(features)
    text = render(("pair", tree_x, tree_y), comma)
    program = parse_program(text, INDEX)
    assert program.ops.shape == program.args.shape
    stack = np.empty(program.stack_size)
    fx, fy = evaluate(program.code, program.code_args, values, stack, rng(0))
    assert same(fx, reference(tree_x, values)) and same(fy, reference(tree_y, values))


@settings(max_examples=150, deadline=None)
@given(tree_x=subtrees, tree_y=subtrees)
def test_stack_size_is_enough(tree_x: Tree, tree_y: Tree) -> None:
    """stack_size covers the deepest the evaluation gets, and evaluate writes nothing beyond it."""
    tree = ("pair", tree_x, tree_y)
    program = parse_program(render(tree, ", "), INDEX)
    assert program.stack_size == deepest_stack(tree)
    sentinel = -1.2345e-300
    buffer = np.full(program.stack_size + 16, sentinel)
    fx, fy = evaluate(program.code, program.code_args, FEATURES, buffer[: program.stack_size], rng(0))
    assert (buffer[program.stack_size :] == sentinel).all()
    assert same(fx, reference(tree_x, FEATURES)) and same(fy, reference(tree_y, FEATURES))


def test_stack_size_examples() -> None:
    assert parse_program("pair(1.0, 2.0)", INDEX).stack_size == 2
    # first child first: 1, 2, 3, 4 are on the stack before the first add
    assert parse_program("pair(add(1.0, add(2.0, add(3.0, 4.0))), 5.0)", INDEX).stack_size == 4
    # each add leaves one value: never more than two
    assert parse_program("pair(add(add(add(1.0, 2.0), 3.0), 4.0), 5.0)", INDEX).stack_size == 2
    # qif's condition is popped before its branch: the branch starts from the same height
    assert parse_program("pair(qif(1.0, 2.0, add(3.0, 4.0), 5.0), 6.0)", INDEX).stack_size == 2


@pytest.mark.parametrize(
    ("text", "draws"),
    [
        ("pair(qif(1.0, 2.0, 0.0, uniform_noise), 0.0)", 0),  # a <= b: the noise branch is not taken
        ("pair(qif(2.0, 1.0, 0.0, uniform_noise), 0.0)", 1),
        ("pair(qif(1.0, 2.0, uniform_noise, add(uniform_noise, uniform_noise)), uniform_noise)", 2),
        ("pair(qif(2.0, 1.0, uniform_noise, add(uniform_noise, uniform_noise)), uniform_noise)", 3),
    ],
)
def test_qif_evaluates_only_the_branch_it_takes(text: str, draws: int) -> None:
    """A branch not taken is not evaluated: its noise leaves draw nothing from the stream."""
    program = parse_program(text, INDEX)
    state = rng(5)
    evaluate(program.code, program.code_args, FEATURES, np.empty(program.stack_size), state)
    expected = rng(5)
    for _ in range(draws):
        next_u64(expected)
    assert state[0] == expected[0]


def test_program_text_is_kept() -> None:
    program = parse_program("  pair(dog_x, 1.0)\n", INDEX)
    assert isinstance(program, Program) and program.text == "pair(dog_x, 1.0)" and len(program) == 3
