"""Every reference to a project document leads somewhere: `path.md#anchor` names a file
that exists and a heading of it with that anchor, and a bare `docs/....md` path names a
file that exists. The specification the code once cited as SPEC.md is docs/world.md; no
file may still cite the old name.

Anchors are computed as GitHub computes them for headings: lowercase, every character
that is not a letter, digit, space, hyphen or underscore dropped, spaces turned into
hyphens, and a repeated heading given -1, -2, ... in order.
"""

from __future__ import annotations

import re
import subprocess
from pathlib import Path

import pytest

REPOSITORY = Path(__file__).resolve().parent.parent
SCANNED_SUFFIXES = (".py", ".md", ".yaml", ".toml")
# Generated reports are rewritten by `evolution.paper`, not by hand.
EXCLUDED_PREFIXES = ("docs/reproduction/",)
# This file writes wrong references on purpose, to show that the checker catches them.
THIS_FILE = "tests/test_references.py"

ANCHORED = re.compile(r"([\w./-]*\.md)#([\w-]+)")
BARE_DOCS = re.compile(r"(?<![\w./-])(docs/[\w./-]*\.md)(?!#)")
IN_PAGE = re.compile(r"\]\(#([\w-]+)\)")  # a Markdown link to a heading of the same page
RETIRED = "SPEC.md"
HEADING = re.compile(r"^#{1,6}\s+(.*?)\s*#*\s*$")
FENCE = re.compile(r"^\s*(```|~~~)")


def heading_anchors(markdown: str) -> set[str]:
    """The anchors GitHub gives the headings of `markdown` (code blocks are not headings)."""
    anchors: set[str] = set()
    seen: dict[str, int] = {}
    in_code = False
    for line in markdown.splitlines():
        if FENCE.match(line):
            in_code = not in_code
            continue
        heading = None if in_code else HEADING.match(line)
        if heading is None:
            continue
        slug = re.sub(r"[^\w\- ]", "", heading.group(1).lower()).replace(" ", "-")
        count = seen.get(slug, 0)
        seen[slug] = count + 1
        anchors.add(slug if count == 0 else f"{slug}-{count}")
    return anchors


def reference_problems(name: str, text: str, root: Path) -> list[str]:
    """Every broken reference in the text of file `name` (relative to `root`), one line each:
    `file:line: reference: what is wrong`.

    A path is looked up from the repository's root, then from the referring file's folder.
    """
    page_anchors: dict[Path, set[str]] = {}

    def anchors_of(path: Path) -> set[str]:
        if path not in page_anchors:
            page_anchors[path] = heading_anchors(path.read_text(encoding="utf-8"))
        return page_anchors[path]

    def resolve(path: str) -> Path | None:
        for base in (root, (root / name).parent):
            if (base / path).is_file():
                return base / path
        return None

    own_anchors = heading_anchors(text) if name.endswith(".md") else set()
    problems = []
    for number, line in enumerate(text.splitlines(), start=1):
        where = f"{name}:{number}"
        if RETIRED in line:
            problems.append(f"{where}: {RETIRED}: retired, cite a section of docs/world.md instead")
        for match in ANCHORED.finditer(line):
            path, anchor = match.groups()
            target = resolve(path)
            if target is None:
                problems.append(f"{where}: {match.group(0)}: no such file")
            elif anchor not in anchors_of(target):
                problems.append(f"{where}: {match.group(0)}: {path} has no heading with that anchor")
        for match in BARE_DOCS.finditer(line):
            if resolve(match.group(1)) is None:
                problems.append(f"{where}: {match.group(1)}: no such file")
        if name.endswith(".md"):
            for match in IN_PAGE.finditer(line):
                if match.group(1) not in own_anchors:
                    problems.append(f"{where}: #{match.group(1)}: no heading with that anchor in this page")
    return problems


def scanned_files() -> list[str]:
    """The repository's tracked text files that may hold references."""
    try:
        listing = subprocess.run(["git", "ls-files"], cwd=REPOSITORY, capture_output=True, text=True, check=True)
    except (OSError, subprocess.CalledProcessError):
        pytest.skip("not a git checkout")
    return [
        name
        for name in listing.stdout.splitlines()
        if name.endswith(SCANNED_SUFFIXES)
        and not name.startswith(EXCLUDED_PREFIXES)
        and name != THIS_FILE
        and (REPOSITORY / name).is_file()
    ]


def test_every_reference_names_an_existing_file_and_heading() -> None:
    """No tracked file cites a missing document, a missing heading, or SPEC.md."""
    problems = [
        problem
        for name in scanned_files()
        for problem in reference_problems(name, (REPOSITORY / name).read_text(encoding="utf-8"), REPOSITORY)
    ]
    assert not problems, "broken references:\n" + "\n".join(problems)


def test_the_checker_catches_a_wrong_anchor_a_missing_file_and_the_retired_name(tmp_path: Path) -> None:
    """The checker is not vacuous: on a small repository it accepts the good references
    (a repeated heading's -1 included) and names each bad one with file and line."""
    (tmp_path / "docs").mkdir()
    (tmp_path / "docs" / "guide.md").write_text(
        "# The guide\n\n## Fence rule\n\n```\n# not a heading\n```\n\n## Fence rule\n\n[back](#the-guide)\n"
    )
    text = (
        "see docs/guide.md#fence-rule and docs/guide.md#fence-rule-1, or docs/guide.md itself\n"
        "see docs/guide.md#not-a-heading\n"
        "see docs/missing.md and notes.md#anything\n"
        "as SPEC.md said\n"
    )
    assert reference_problems("src/module.py", text, tmp_path) == [
        "src/module.py:2: docs/guide.md#not-a-heading: docs/guide.md has no heading with that anchor",
        "src/module.py:3: notes.md#anything: no such file",
        "src/module.py:3: docs/missing.md: no such file",
        "src/module.py:4: SPEC.md: retired, cite a section of docs/world.md instead",
    ]
    page = "# Page\n\n[ok](#page) and [bad](#elsewhere)\n"
    assert reference_problems("docs/page.md", page, tmp_path) == [
        "docs/page.md:3: #elsewhere: no heading with that anchor in this page"
    ]
    guide = (tmp_path / "docs" / "guide.md").read_text()
    assert heading_anchors(guide) == {"the-guide", "fence-rule", "fence-rule-1"}


def test_every_experiment_names_a_scenario_file_and_the_sweeps_folder_exists() -> None:
    from evolution.studies.experiments import EXPERIMENTS, SCENARIOS, SWEEP_FOLDER

    assert SCENARIOS == REPOSITORY / "scenarios" and SWEEP_FOLDER.is_dir()
    assert [e.name for e in EXPERIMENTS if not (SCENARIOS / e.scenario).is_file()] == []
