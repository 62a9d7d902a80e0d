"""The paper's experiments, in one table: what each is, which scenario it runs, what the
paper reports for it and which of the paper's figures it feeds.

`python -m evolution.paper` runs them (paper.py) and the report (paper_report.py) shows
them; both read this table and nothing else names an experiment. An adaptability
variant's label is derived from what its scenario changes in the base it extends.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Any, Literal

from shepherd_pymunk.scenario.loading import changed_settings, load_scenario
from shepherd_pymunk.scenario.schema import Scenario

REPOSITORY = Path(__file__).resolve().parents[2]  # evolution/studies/ -> the repository
SCENARIOS = REPOSITORY / "scenarios"
ONE_DOG_FEATURES = Scenario.model_fields["features"].default  # what simple-dog reads

Kind = Literal["baseline", "evolution", "split", "adaptability"]


@dataclass(frozen=True)
class Experiment:
    """One experiment of the reproduction.

    `scenario` is a file under scenarios/; `paper` the paper's mean and standard error
    over 10,000 episodes (None where it gives no number); `compared_with` what the paper
    says of it; `figure` the paper's figure it feeds.
    """

    name: str  # its key in results.json and its row in the report
    kind: Kind
    scenario: str
    paper: tuple[float, float] | None
    compared_with: str
    figure: str

    def load(self) -> Scenario:
        """The experiment's scenario, as the file states it."""
        return load_scenario(SCENARIOS / self.scenario)


# What the paper reports for its evolved dogs (mean, SE over 10,000 episodes;
# docs/world.md#the-papers-numbers): every evolution is compared with one of these.
#: The one-dog search the committed studies (this report, the future study) were measured with;
#: scenarios/one_dog.yaml has since added racing and restarts to it (docs/results/search.md).
MEASURED_ONE_DOG = "search/one_dog_relative_features.yaml"
#: The three-dog search they were measured with; scenarios/three_dogs.yaml has since added a size
#: limit and 100 more generations to it.
MEASURED_THREE_DOGS = "search/three_dogs_relative_rank.yaml"
PAPER_ONE_DOG = (0.743, 0.003)
PAPER_THREE_DOGS = (0.780, 0.003)

# The paper's evolved numbers come from the authors' final runs, which used four functions;
# each evolution runs with the paper's six functions and with those four.
EXPERIMENTS = (
    Experiment("rand-dog", "baseline", "paper/one_dog.yaml", (0.054, 0.001), "a random force each step", "Figure 3"),
    Experiment("simple-dog", "baseline", "paper/one_dog.yaml", (0.640, 0.002), "the hand-written dog", "Figure 3"),
    Experiment(
        "strombom",
        "baseline",
        "paper/one_dog.yaml",
        None,
        "not in the paper: the reference heuristic (Strömbom et al. 2014)",
        "Figure 3",
    ),
    Experiment(
        "one-dog evolved", "evolution", "paper/one_dog.yaml", PAPER_ONE_DOG, "above simple-dog", "Figures 2 and 3"
    ),
    Experiment("split-dog", "split", "paper/one_dog.yaml", None, "below rand-dog (no number)", "Figure 3"),
    Experiment(
        "three-dog evolved",
        "evolution",
        "paper/three_dogs.yaml",
        PAPER_THREE_DOGS,
        "above the one-dog controller",
        "Figure 3",
    ),
    Experiment(
        "one-dog evolved, four functions",
        "evolution",
        "four_functions/one_dog.yaml",
        PAPER_ONE_DOG,
        "above simple-dog",
        "Figure 3",
    ),
    Experiment(
        "three-dog evolved, four functions",
        "evolution",
        "four_functions/three_dogs.yaml",
        PAPER_THREE_DOGS,
        "above the one-dog controller",
        "Figure 3",
    ),
    # Beyond the paper: the shipped scenarios' search (docs/world.md#search-options), same seed.
    # Their measured ones: MEASURED_ONE_DOG, MEASURED_THREE_DOGS.
    Experiment(
        "one-dog evolved, improved search",
        "evolution",
        MEASURED_ONE_DOG,
        PAPER_ONE_DOG,
        "the paper's one-dog result",
        "Figure 3",
    ),
    Experiment(
        "three-dog evolved, improved search",
        "evolution",
        MEASURED_THREE_DOGS,
        PAPER_THREE_DOGS,
        "the paper's three-dog result",
        "Figure 3",
    ),
    *(
        Experiment(
            f"adaptability/{variant}",
            "adaptability",
            scenario,
            None,
            "the evolved three-dog controller against simple-dog",
            "Figure 4",
        )
        for variant, scenario in (
            ("reference", "paper/three_dogs.yaml"),
            ("five_sheep", "adaptability/five_sheep.yaml"),
            ("hundred_sheep", "adaptability/hundred_sheep.yaml"),
            ("fast_sheep", "adaptability/fast_sheep.yaml"),
            ("weak_clustering", "adaptability/weak_clustering.yaml"),
            ("lower_half_spawn", "adaptability/lower_half_spawn.yaml"),
        )
    ),
)
BY_NAME = {experiment.name: experiment for experiment in EXPERIMENTS}
# The controller the adaptability study runs: the best three-dog controller found.
ADAPTABILITY_CONTROLLER = "three-dog evolved, improved search"
# The run that the split-dog experiment cuts short, and whose growth of fitness Figure 2 shows.
ONE_DOG_RUN = "one-dog evolved"
# The committed seed studies (`python -m evolution.sweep`) the report's seed-spread table shows:
# (label, folder under docs/sweeps/).
SWEEPS = (
    ("one dog, the paper's search", "paper_one_dog"),
    ("one dog, improved search", "one_dog_relative_features"),
    ("three dogs, the paper's search", "paper_three_dogs"),
    ("three dogs, improved search", "three_dogs_relative_rank"),
)
SWEEP_FOLDER = REPOSITORY / "docs" / "sweeps"


def of_kind(*kinds: Kind) -> list[Experiment]:
    """The experiments of these kinds, in the table's order."""
    return [experiment for experiment in EXPERIMENTS if experiment.kind in kinds]


def one_dog_version(scenario: Scenario) -> Scenario:
    """The scenario with a single dog that sees only what simple-dog needs, as the paper's does."""
    return scenario.with_overrides(**{"dogs.count": 1, "features": ONE_DOG_FEATURES, "feature_frame": "absolute"})


# The settings that say what a dog sees and how: a program means the same only with the same.
VIEW_KEYS = ("features", "feature_frame", "steering_anchor", "centre_of_mass_over", "steering_distance")


def dog_view(scenario: Scenario) -> dict[str, Any]:
    """What the dogs of `scenario` see, as overrides for another scenario: the VIEW_KEYS and,
    for dogs that read the strombom group, the `strombom:` values the scenario sets, which
    place that group's target (docs/world.md#strombom-feature)."""
    view = {key: getattr(scenario, key) for key in VIEW_KEYS}
    if "strombom" in scenario.features:
        settings = scenario.strombom.model_dump(exclude_none=True)
        view |= {f"strombom.{key}": value for key, value in settings.items()}
    return view


def variant_label(experiment: Experiment) -> str:
    """An adaptability variant's label: what its scenario changes in the reference's
    (`sheep.count = 5`), or `unchanged`."""
    reference = BY_NAME["adaptability/reference"].load()
    changes = changed_settings(experiment.load(), reference)
    if not changes:
        return "unchanged"
    return ", ".join(f"{key} = {_plain(value)}" for key, value in changes.items())


def _plain(value: Any) -> str:
    if isinstance(value, float) and value.is_integer():
        return str(int(value))
    if isinstance(value, list):
        return f"[{', '.join(_plain(item) for item in value)}]"
    return str(value)
