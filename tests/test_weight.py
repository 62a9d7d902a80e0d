"""The repository stays light: committed pictures at the size a page needs
(shepherd_pymunk/pictures/png.py writes every figure as a palette PNG), and docs/ within its budget."""

from __future__ import annotations

from pathlib import Path

from PIL import Image

REPOSITORY = Path(__file__).resolve().parent.parent
DOCS = REPOSITORY / "docs"
#: The working tree's docs/ at most (issue 34: 25 MB).
DOCS_BUDGET = 25_000_000


def test_docs_stay_within_their_budget() -> None:
    total = sum(path.stat().st_size for path in DOCS.rglob("*") if path.is_file())
    assert total <= DOCS_BUDGET, f"docs/ holds {total / 1e6:.1f} MB, over {DOCS_BUDGET / 1e6:.0f} MB"


def test_committed_pictures_are_palette_pngs() -> None:
    """A full-colour PNG is three to four times the palette one a page shows alike."""
    full_colour = []
    for path in sorted(DOCS.rglob("*.png")):
        with Image.open(path) as image:
            if image.mode != "P":
                full_colour.append(f"{path.relative_to(REPOSITORY)} ({image.mode})")
    assert not full_colour, "re-encode with shepherd_pymunk.pictures.png.compact: " + ", ".join(full_colour)
