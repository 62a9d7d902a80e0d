"""The feature table: every value a dog or a sheep program can read, in one place
(docs/world.md#dog-features, docs/world.md#sheep-program).

Each feature group has a row, for the dogs' programs or the sheep's (`agent`): its
terminal names, whether its values are points (an x and a y) or a number, the frame its
points are given in, and the reach of its values. The engines' layout (`world.geometry`),
the scenario's terminal names, the simplifier's ranges (`analysis.ranges`), the
environments' observation spaces and the docs all read this table.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal, Protocol

#: Where a group's points are given: always as they are (`absolute`), in the scenario's
#: `feature_frame` (`scenario`: absolute, or relative to the dog), or in the sheep program's
#: `sheep_program.frame` (`sheep`: absolute, or relative to the sheep).
Frame = Literal["absolute", "scenario", "sheep"]
#: Whose program reads a group: every dog's, or the sheep's.
Agent = Literal["dog", "sheep"]
#: What bounds a value: the field, the field widened by the steering distance, the dog's
#: index among the dogs, a flag (0 or 1), a count of sheep (0 to N_s), or a component of
#: an axis' unit vector (-1, 0 or 1).
Reach = Literal["field", "steering", "rank", "flag", "flock", "unit", "steps"]
#: The reaches of whole numbers: bounds that no rounding passes.
WHOLE_NUMBER_REACHES = ("rank", "flag", "flock", "unit", "steps")
#: The group whose point is the dog's memory (docs/world.md#memory): in the scenario's frame,
#: but after the numbers of the groups before it, so outside `relative_span`'s run of points.
MEMORY = "memory"


class _Count(Protocol):
    @property
    def count(self) -> int: ...


class _Dogs(_Count, Protocol):
    @property
    def sight(self) -> float | None: ...


class _Simulation(Protocol):
    @property
    def steps(self) -> int: ...


class _SheepProgram(Protocol):
    @property
    def frame(self) -> str: ...


class _Field(Protocol):
    @property
    def width(self) -> float: ...

    @property
    def height(self) -> float: ...


class ScenarioSettings(Protocol):
    """The settings of a scenario (`schema.Scenario`) that the table's functions read."""

    @property
    def dogs(self) -> _Dogs: ...

    @property
    def sheep(self) -> _Count: ...

    @property
    def sheep_program(self) -> _SheepProgram: ...

    @property
    def simulation(self) -> _Simulation: ...

    @property
    def field(self) -> _Field: ...

    @property
    def features(self) -> list[str]: ...

    @property
    def sheep_senses(self) -> list[str]: ...

    @property
    def feature_frame(self) -> str: ...

    @property
    def steering_distance(self) -> float: ...


@dataclass(frozen=True)
class FeatureGroup:
    """One row of the feature table: a group of terminals the scenario enables by name."""

    name: str
    prefix: str  # a point's terminals are <prefix>_x and <prefix>_y; a number's is <prefix>
    point: bool
    frame: Frame
    reach: Reach
    per_other_dog: bool  # one point per other dog (other1, other2, ...)
    meaning: str
    # Computed from the sheep the dog sees (docs/world.md#vision): with dogs.vision R, a
    # point within R of the dog, or the dog itself.
    sighted: bool = False
    # Numbers, each terminal's name and reach: the group's (else one, `prefix`), or after a
    # point group's point, always absolute.
    numbers: tuple[tuple[str, Reach], ...] = ()
    agent: Agent = "dog"
    # More points of the group, each named <prefix>_x and <prefix>_y, after its first.
    more_points: tuple[str, ...] = ()

    def names(self, dog_count: int) -> list[str]:
        """The group's terminal names in a world of `dog_count` dogs (empty: no other dog)."""
        numbers = [name for name, _ in self.numbers]
        if not self.point:
            return numbers or [self.prefix]
        prefixes = (
            [f"{self.prefix}{i}" for i in range(1, dog_count)]
            if self.per_other_dog
            else [self.prefix, *self.more_points]
        )
        return [f"{prefix}_{axis}" for prefix in prefixes for axis in "xy"] + numbers


FEATURE_TABLE: tuple[FeatureGroup, ...] = (
    FeatureGroup("position", "dog", True, "absolute", "field", False, "the dog's own position"),
    FeatureGroup("other_dogs", "other", True, "scenario", "field", True, "every other dog's position, in index order"),
    FeatureGroup(
        "nearest_free_sheep",
        "nfs",
        True,
        "scenario",
        "field",
        False,
        "the nearest free sheep it sees ((W, H) when none is free; the dog itself when it sees none, with dogs.vision)",
        sighted=True,
    ),
    FeatureGroup(
        "centre_of_mass",
        "com",
        True,
        "scenario",
        "field",
        False,
        "the centre of mass of the free sheep it sees (or of every sheep it sees, with centre_of_mass_over: all)",
        sighted=True,
    ),
    FeatureGroup(
        "steering_point",
        "steer",
        True,
        "scenario",
        "steering",
        False,
        "steering_distance beyond the nearest free sheep, on the ray from the steering anchor",
        sighted=True,
    ),
    FeatureGroup(
        "path",
        "way",
        True,
        "scenario",
        "steering",
        False,
        "the next waypoint of the shortest path from the centre of mass to the pen's entrance round the fences "
        "and obstacles, and the steering point with that waypoint as its anchor (waysteer_x, waysteer_y)",
        more_points=("waysteer",),
    ),
    FeatureGroup("fence", "fence", True, "scenario", "field", False, "the nearest point of any fence or obstacle"),
    FeatureGroup(
        "strombom",
        "stb",
        True,
        "scenario",
        "steering",
        False,
        "the point Strömbom's heuristic, with the scenario's strombom: parameters, sends the dog to "
        "(docs/world.md#strombom-feature)",
    ),
    FeatureGroup(
        "pen",
        "pen",
        True,
        "scenario",
        "field",
        False,
        "the pen entrance's midpoint, and the unit vector into the pen (into_x, into_y; (1, 0) in the pen frame)",
        numbers=(("into_x", "unit"), ("into_y", "unit")),
    ),
    FeatureGroup("rank", "dog_rank", False, "absolute", "rank", False, "the dog's index among the dogs"),
    FeatureGroup(
        "vision",
        "vision",
        False,
        "absolute",
        "flock",
        False,
        "whether the dog sees a free sheep (1 or 0), and how many it sees",
        numbers=(("sees", "flag"), ("seen", "flock")),
    ),
    FeatureGroup(
        MEMORY,
        "mem",
        True,
        "scenario",
        "field",
        False,
        "where the dog last saw the centre of mass of the free sheep it sees, and how many steps ago (mem_age); "
        "before it has seen any, the centre of the sheep's spawn region (docs/world.md#memory)",
        numbers=(("mem_age", "steps"),),
    ),
    # The sheep program's terminals (docs/world.md#sheep-program), always all of them.
    FeatureGroup(
        "sheep_position", "sheep", True, "absolute", "field", False, "the sheep's own position", agent="sheep"
    ),
    FeatureGroup(
        "nearest_dog",
        "ndog",
        True,
        "sheep",
        "field",
        False,
        "the nearest dog (the lowest index on a tie)",
        agent="sheep",
    ),
    FeatureGroup(
        "flock_centre", "flock", True, "sheep", "field", False, "the mean position of the free sheep", agent="sheep"
    ),
    FeatureGroup("entrance", "entrance", True, "sheep", "field", False, "the pen entrance's midpoint", agent="sheep"),
)

#: The dogs' group names, in the engines' layout order.
FEATURE_GROUPS = tuple(group.name for group in FEATURE_TABLE if group.agent == "dog")
#: The sheep program's group names, in its layout order.
SHEEP_FEATURE_GROUPS = tuple(group.name for group in FEATURE_TABLE if group.agent == "sheep")
#: What a sheep senses by default under coevolution: not where the pen is (issue 18's decision).
COEVOLUTION_SENSES = tuple(name for name in SHEEP_FEATURE_GROUPS if name != "entrance")
_BY_NAME = {group.name: group for group in FEATURE_TABLE}


@dataclass(frozen=True)
class Feature:
    """One terminal: its name, its group, its axis (None for a number) and its place in the layout."""

    name: str
    group: FeatureGroup
    axis: Literal["x", "y"] | None
    index: int
    reach: Reach


def feature_group(name: str) -> FeatureGroup:
    """The table's row of group `name`."""
    return _BY_NAME[name]


def layout(dog_count: int, agent: Agent = "dog") -> list[Feature]:
    """Every feature the engines compute for a dog among `dog_count` (or with `agent`
    "sheep", for a sheep), enabled or not, in order."""
    features: list[Feature] = []
    for group in FEATURE_TABLE:
        if group.agent != agent:
            continue
        reaches = dict(group.numbers)
        for name in group.names(dog_count):
            axis = name[-1] if group.point and name not in reaches else None
            reach = reaches.get(name, group.reach)
            features.append(Feature(name, group, axis, len(features), reach))  # type: ignore[arg-type]
    return features


def all_feature_names(dog_count: int) -> list[str]:
    """Every terminal the engines compute for a dog, in their fixed order (enabled or not)."""
    return [feature.name for feature in layout(dog_count)]


def feature_group_names(group: str, dog_count: int) -> list[str]:
    """The terminal names of one feature group for a world with `dog_count` dogs."""
    return _BY_NAME[group].names(dog_count)


def sheep_feature_names() -> list[str]:
    """Every terminal a sheep program reads, in the engines' fixed order."""
    return [feature.name for feature in layout(1, "sheep")]


def feature_offsets(dog_count: int, agent: Agent = "dog") -> dict[str, int]:
    """Where each group of `agent`'s starts in its layout (an empty group starts where the next does)."""
    offsets, at = {}, 0
    for group in FEATURE_TABLE:
        if group.agent != agent:
            continue
        offsets[group.name] = at
        at += len(group.names(dog_count))
    return offsets


def enabled_features(scenario: ScenarioSettings, agent: Agent = "dog") -> list[Feature]:
    """The features the scenario's dogs read (with `agent` "sheep": a sheep program, every
    one of its layout), in layout order (their index is the layout's)."""
    if agent == "sheep":
        senses = set(scenario.sheep_senses)
        return [feature for feature in layout(scenario.dogs.count, "sheep") if feature.group.name in senses]
    enabled = set(scenario.features)
    return [feature for feature in layout(scenario.dogs.count) if feature.group.name in enabled]


def feature_index(scenario: ScenarioSettings) -> dict[str, int]:
    """The scenario's enabled terminal names, mapped to their index in the engines' layout."""
    return {feature.name: feature.index for feature in enabled_features(scenario)}


def terminal_index(scenario: ScenarioSettings, agent: Agent = "dog") -> dict[str, int]:
    """The terminals a program of `agent`'s may read in the scenario, mapped to their index in
    the engines' layout: the dogs' enabled features (`feature_index`), or every sheep terminal."""
    return sheep_terminal_index(scenario) if agent == "sheep" else feature_index(scenario)


def sheep_terminal_index(scenario: ScenarioSettings) -> dict[str, int]:
    """The sheep-program terminals the scenario's sheep sense, mapped to their index in the
    engines' layout (which holds every sheep terminal, sensed or not)."""
    return {feature.name: feature.index for feature in enabled_features(scenario, "sheep")}


def is_relative(feature: Feature, scenario: ScenarioSettings) -> bool:
    """Whether the feature is a point given relative to the agent reading it (point - own position)."""
    if feature.axis is None:
        return False
    if feature.group.frame == "sheep":
        return scenario.sheep_program.frame == "relative"
    return feature.group.frame == "scenario" and scenario.feature_frame == "relative"


def in_pen_frame(feature: Feature, scenario: ScenarioSettings) -> bool:
    """Whether the feature is a point given in the pen's frame (`feature_frame: pen`): the
    dog's own position and every point in the scenario's frame."""
    return (
        scenario.feature_frame == "pen"
        and feature.group.agent == "dog"
        and feature.axis is not None
        and feature.group.frame in ("scenario", "absolute")
    )


def feature_bounds(feature: Feature, scenario: ScenarioSettings) -> tuple[float, float]:
    """The values the feature can take, as exact bounds before rounding (docs/world.md#feature-ranges).

    Positions lie in [0, W] or [0, H]; the steering point s further out on either side; the
    rank in [0, dogs - 1]; a flag in [0, 1]; a count of sheep in [0, N_s]; a unit vector's
    component in [-1, 1]. A point in the pen frame lies within the field's larger side of
    the entrance ([-M, M], M that side, plus s for the steering point). A relative point
    p - d lies in [low - extent, high]; one computed from the sheep a dog sees within
    dogs.vision R also in [-R, R] ([-R - s, R + s] for the steering point).
    """
    whole = {
        "rank": (0.0, scenario.dogs.count - 1.0),
        "flag": (0.0, 1.0),
        "flock": (0.0, float(scenario.sheep.most)),
        "unit": (-1.0, 1.0),
        "steps": (0.0, float(scenario.simulation.steps)),
    }
    if feature.reach in whole:
        return whole[feature.reach]
    extent = scenario.field.width if feature.axis == "x" else scenario.field.height
    s = scenario.steering_distance
    if in_pen_frame(feature, scenario):
        reach = max(scenario.field.width, scenario.field.height) + (s if feature.reach == "steering" else 0.0)
        return -reach, reach
    low, high = (-s, extent + s) if feature.reach == "steering" else (0.0, extent)
    if is_relative(feature, scenario):
        low -= extent
        vision = scenario.dogs.sight
        if feature.group.sighted and vision is not None:
            sight = vision + s if feature.reach == "steering" else vision
            low, high = max(low, -sight), min(high, sight)
    return low, high
