"""`python -m evolution.study NAME` and `python -m evolution.train_ppo`: every study keeps the
contract (build_parser, main, its name as prog), the help lists each with its own one-line
description without importing any, a bad name is one line, and PPO training is reached only
when it runs."""

from __future__ import annotations

import inspect
import subprocess
import sys

import pytest
from helpers import SCENARIOS, python_output

from evolution import study
from evolution.studies.command import summary


@pytest.mark.parametrize("name", sorted(study.STUDIES))
def test_every_study_has_the_contract_and_the_help_s_description(name: str) -> None:
    module = study.study_module(name)
    parser = module.build_parser()
    assert parser.prog == f"python -m evolution.study {name}"
    assert parser.description == study.description(name) == summary(module.__doc__)
    assert list(inspect.signature(module.main).parameters) == ["argv"]


def test_the_help_lists_every_study_and_imports_none() -> None:
    code = (
        "import sys; from evolution.study import build_parser; text = build_parser().format_help(); "
        "print(sorted(m for m in sys.modules if m.startswith('evolution.studies.') and m != "
        "'evolution.studies.command' or m.split('.')[0] in ('torch', 'stable_baselines3'))); "
        "print(text)"
    )
    imported, *text = python_output(code).splitlines()
    assert imported == "[]"
    listed = [line.split()[0] for line in text[text.index("studies:") + 1 :] if line.strip()]
    assert listed == list(study.STUDIES)


def test_an_unknown_study_is_one_line_and_status_2() -> None:
    result = subprocess.run([sys.executable, "-m", "evolution.study", "futur"], capture_output=True, text=True)
    assert result.returncode == 2 and result.stdout == ""
    assert result.stderr == f"error: 'futur': no such study; the studies are {', '.join(study.STUDIES)}\n"


def test_train_ppo_imports_neither_torch_nor_stable_baselines3_until_it_runs() -> None:
    code = (
        "import sys, evolution.train_ppo, evolution.study, evolution.console; "
        "print(sorted(m for m in ('torch', 'stable_baselines3') if m in sys.modules))"
    )
    assert python_output(code) == "[]\n"


def test_train_ppo_without_stable_baselines3_says_which_extra_in_one_line() -> None:
    code = (
        "import sys; sys.modules['stable_baselines3'] = None; from evolution.cli import run_command; "
        "from evolution.train_ppo import main; run_command(main)"
    )
    scenario = str(SCENARIOS / "paper" / "one_dog.yaml")
    result = subprocess.run([sys.executable, "-c", code, scenario], capture_output=True, text=True)
    assert result.returncode == 2 and len(result.stderr.splitlines()) == 1
    assert result.stderr.startswith("error: python -m evolution.train_ppo needs the rl-train extra")
