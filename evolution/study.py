"""`python -m evolution.study NAME [args]`: run one of the studies of docs/results/.

    python -m evolution.study --help                 # every study, one line each
    python -m evolution.study future --check         # what a rerun of the future study would write
    python -m evolution.study gallery --table

Each study is a module of `evolution.studies` with `build_parser()` and `main(argv)`, named in
STUDIES and imported only when it runs (a study that needs an extra does not burden the
others). A study's bad argument or input is one line and exit status 2.
"""

from __future__ import annotations

import argparse
import ast
import importlib
import importlib.util
from collections.abc import Sequence
from pathlib import Path
from types import ModuleType

from .cli import UserError, run_command
from .studies.command import PROG, summary

#: Each study's name on the command line and its module.
STUDIES = {
    "baselines": "evolution.studies.baselines",
    "divergence": "evolution.studies.divergence",
    "future": "evolution.studies.future",
    "parity": "evolution.studies.parity",
    "obstacles": "evolution.studies.obstacles",
    "coevolution": "evolution.studies.coevolution",
    "learning": "evolution.studies.learning",
    "sheep-caps": "evolution.studies.sheep_caps",
    "stop-rule": "evolution.studies.stop_rule",
    "time-to-quality": "evolution.studies.time_to_quality",
    "prune": "evolution.studies.prune",
    "tune-strombom": "evolution.studies.tune_strombom",
    "gallery": "evolution.studies.gallery",
    "reanalyse": "evolution.studies.reanalyse",
    "generalisation": "evolution.studies.generalisation",
}


def description(name: str) -> str:
    """Study `name`'s one-line description, from its module's docstring, without importing it."""
    spec = importlib.util.find_spec(STUDIES[name])
    assert spec is not None and spec.origin is not None, STUDIES[name]
    return summary(ast.get_docstring(ast.parse(Path(spec.origin).read_text(encoding="utf-8"))) or "")


def study_module(name: str) -> ModuleType:
    """Study `name`'s module; UserError for an unknown name or a study whose extra is missing."""
    if name not in STUDIES:
        raise UserError(f"{name!r}: no such study; the studies are {', '.join(STUDIES)}")
    try:
        return importlib.import_module(STUDIES[name])
    except ImportError as error:
        raise UserError(f"study {name} needs {error.name or 'a library'}, which cannot be imported") from None


def build_parser() -> argparse.ArgumentParser:
    """The command's arguments: a study's name, then that study's own."""
    listing = "\n".join(f"  {name:<16} {description(name)}" for name in STUDIES)
    parser = argparse.ArgumentParser(
        prog=PROG,
        description="Run one of the studies of docs/results/ (each has its own --help).",
        epilog=f"studies:\n{listing}",
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    parser.add_argument("study", metavar="NAME", help=f"the study: {', '.join(STUDIES)}")
    parser.add_argument("arguments", nargs=argparse.REMAINDER, metavar="...", help="the study's arguments")
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Run the study named first with the arguments after it."""
    args = build_parser().parse_args(argv)
    return study_module(args.study).main(args.arguments)


if __name__ == "__main__":
    run_command(main)
