"""The DEAP primitive set and its translation for the engines: an encoded tree computes what
DEAP's own compiled tree computes, the text form reads back to the same program, and
individuals survive pickling into another process."""

from __future__ import annotations

import json
import pickle
from pathlib import Path

import numpy as np
import pytest
from deap import gp
from helpers import MULTI_DOG, make_scenario, python_output, rng
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from evolution.gp.primitives import Individual, Language, constant_node, encode, language, tree_from_text
from shepherd_pymunk.controllers.loading import program_from_text
from shepherd_pymunk.controllers.program import ProgramError, evaluate
from shepherd_pymunk.scenario.features import all_feature_names, feature_index
from shepherd_pymunk.scenario.schema import Scenario

pytestmark = pytest.mark.usefixtures("compiled")  # every test here runs compiled code

ONE_DOG = Scenario()
THREE_DOGS = make_scenario(**MULTI_DOG)
LANGUAGES = {id(ONE_DOG): language(ONE_DOG), id(THREE_DOGS): language(THREE_DOGS)}
SPECIAL = [0.0, -0.0, 1.0, -1.0, 1e308, -1e308, 1e-308, float("inf"), float("-inf"), float("nan")]


@st.composite
def subtrees(draw: st.DrawFn, lang: Language, depth: int) -> list:
    """A float-typed subtree: features, constants (zero and extremes included), functions."""
    if depth == 0 or draw(st.booleans()):
        if draw(st.booleans()):
            return [draw(st.sampled_from(lang.leaves[:-1]))]
        value = draw(
            st.one_of(st.sampled_from([0.0, -0.0, 1.0, 1e300]), st.floats(allow_nan=False, allow_infinity=False))
        )
        return [constant_node(value)]
    function = draw(st.sampled_from(lang.functions))
    nodes = [function]
    for _ in range(function.arity):
        nodes += draw(subtrees(lang, depth - 1))
    return nodes


@st.composite
def trees(draw: st.DrawFn, lang: Language) -> Individual:
    """A whole individual: pair(x, y)."""
    return Individual([lang.root, *draw(subtrees(lang, 5)), *draw(subtrees(lang, 5))])


def feature_values(count: int) -> st.SearchStrategy[list[float]]:
    """Feature inputs, often equal to each other or special (to exercise qif and div)."""
    return st.lists(st.one_of(st.sampled_from(SPECIAL), st.floats()), min_size=count, max_size=count)


def same(a: float, b: float) -> bool:
    """Equal, or both NaN."""
    return a == b or (np.isnan(a) and np.isnan(b))


def engine_output(tree: Individual, lang: Language, scenario: Scenario, values: list[float]) -> tuple[float, float]:
    """Evaluate the encoded tree as the engines do, the features placed in the engines' layout."""
    program = encode(tree, lang)
    layout = np.zeros(len(all_feature_names(scenario.dogs.count)))
    for name, value in zip(scenario.feature_names(), values):
        layout[feature_index(scenario)[name]] = value
    return evaluate(program.code, program.code_args, layout, np.empty(program.stack_size), rng(1))


@pytest.mark.parametrize("scenario", [ONE_DOG, THREE_DOGS], ids=["one-dog", "three-dogs"])
@settings(max_examples=150, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(data=st.data())
def test_encoded_tree_computes_what_deap_computes(scenario: Scenario, data: st.DataObject) -> None:
    lang = LANGUAGES[id(scenario)]
    tree = data.draw(trees(lang))
    values = data.draw(feature_values(len(scenario.feature_names())))
    expected = gp.compile(tree, lang.pset)(*values)
    actual = engine_output(tree, lang, scenario, values)
    assert same(actual[0], expected[0]) and same(actual[1], expected[1]), (str(tree), values, actual, expected)


@settings(max_examples=100, deadline=None)
@given(data=st.data())
def test_text_round_trip(data: st.DataObject) -> None:
    lang = LANGUAGES[id(ONE_DOG)]
    tree = data.draw(trees(lang))
    text = str(tree)
    parsed = program_from_text(text, ONE_DOG)
    encoded = encode(tree, lang)
    np.testing.assert_array_equal(parsed.ops, encoded.ops)
    np.testing.assert_array_equal(parsed.args, encoded.args)
    assert parsed.stack_size == encoded.stack_size and parsed.text == encoded.text == text
    assert str(tree_from_text(text, lang)) == text


def test_protected_division_and_qif() -> None:
    lang = language(ONE_DOG)
    tree = tree_from_text("pair(div(dog_x, sub(nfs_x, nfs_x)), qif(dog_y, nfs_y, 2.5, neg(nfs_y)))", lang)
    assert engine_output(tree, lang, ONE_DOG, [3.0, 4.0, 7.0, 4.0]) == (1.0, 2.5)
    assert engine_output(tree, lang, ONE_DOG, [3.0, 5.0, 7.0, 4.0]) == (1.0, -4.0)
    assert engine_output(tree, lang, ONE_DOG, [3.0, float("nan"), 7.0, 4.0])[1] == -4.0  # NaN <= b is false


def test_the_set_is_typed_and_built_from_the_scenario() -> None:
    scenario = make_scenario(gp={"functions": ["add", "qif"]})
    lang = language(scenario)
    assert lang.root.name == "pair" and lang.root.ret.__name__ == "Pair"
    assert [f.name for f in lang.functions] == ["add", "qif"]
    assert [leaf.name for leaf in lang.leaves[:-1]] == ["dog_x", "dog_y", "nfs_x", "nfs_y"]
    assert lang.is_constant_leaf(lang.leaves[-1])
    assert all(f.ret is float for f in lang.functions)
    assert lang.pset.primitives[lang.root.ret] == [lang.root]  # nothing else makes a Pair
    assert "pair" not in {p.name for p in lang.pset.primitives[float]}  # and no float slot takes one


def test_sets_can_be_built_many_times_in_one_process() -> None:
    first, second, third = language(ONE_DOG), language(THREE_DOGS), language(ONE_DOG)
    text = "pair(add(dog_x, -1.5), nfs_y)"
    assert str(tree_from_text(text, first)) == str(tree_from_text(text, third)) == text
    assert "other1_x" in {leaf.name for leaf in second.leaves[:-1]}


def test_text_with_unknown_names_is_refused() -> None:
    with pytest.raises(ProgramError):
        tree_from_text("pair(com_x, dog_y)", language(ONE_DOG))


def test_constants_print_in_a_form_the_parser_reads() -> None:
    lang = language(ONE_DOG)
    for value in (0.1, -3.0, 1e-7, -2.5e200, 123456789.123):
        tree = Individual([lang.root, constant_node(value), lang.leaves[0]])
        assert program_from_text(str(tree), ONE_DOG).args[1] == value


def test_individuals_unpickle_in_another_process(tmp_path: Path) -> None:
    lang = language(ONE_DOG)
    tree = tree_from_text("pair(qif(dog_x, 25.0, neg(nfs_x), 0.75), div(nfs_y, dog_y))", lang)
    tree.fitness.values = (0.625, 0.0)
    path = tmp_path / "individuals.pkl"
    path.write_bytes(pickle.dumps([tree, Individual(tree)]))
    script = (
        "import json, pickle, sys\n"
        "from evolution.gp.primitives import encode, language\n"
        "from shepherd_pymunk.scenario.schema import Scenario\n"
        "trees = pickle.load(open(sys.argv[1], 'rb'))\n"
        "program = encode(trees[0], language(Scenario()))\n"
        "print(json.dumps([str(trees[0]), trees[0].fitness.values[0], trees[1].fitness.valid,\n"
        "                  program.ops.tolist(), program.args.tolist()]))\n"
    )
    text, fitness, valid, ops, args = json.loads(python_output(script, str(path)))
    expected = encode(tree, lang)
    assert (text, fitness, valid) == (str(tree), 0.625, False)
    assert ops == expected.ops.tolist() and args == expected.args.tolist()
