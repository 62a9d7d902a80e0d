"""The scenario schema: one experiment described completely, validated strictly.

This module is the only place where the paper's parameters are written down, as the
defaults of the schema (see docs/world.md#parameters). Everything else reads them from a
validated :class:`Scenario`.
"""

from __future__ import annotations

import math
import re
import reprlib
from typing import Annotated, Any, Literal

from pydantic import AfterValidator, BaseModel, ConfigDict, Field, ValidationError, field_validator, model_validator

from .counts import CheckedBounds, count_or_range
from .features import COEVOLUTION_SENSES, FEATURE_GROUPS, SHEEP_FEATURE_GROUPS, enabled_features
from .language import FUNCTIONS, PAPER_FUNCTIONS
from .layouts import DrawnObstacles, Layout, LayoutError, box_corners, layouts
from .obstacles import (
    MAX_SEGMENTS,
    Fence,
    Obstacle,
    clipped_area,
    outside_field,
    polygon_meets_rectangle,
    polygons_overlap,
    segment_meets_open_rectangle,
    segments_meet,
)
from .paths import build_sight, unreachable_from
from .trees import MAX_MEAN_SIZE, MIN_SHARE_WITHIN, leaf_chances, mean_size, share_within, smallest_size

PositiveFloat = Annotated[float, Field(gt=0, allow_inf_nan=False)]
NonNegativeFloat = Annotated[float, Field(ge=0, allow_inf_nan=False)]
FiniteFloat = Annotated[float, Field(allow_inf_nan=False)]

#: Seeds are integers 0 <= seed < SEED_LIMIT: the scenario's `seed` and every command's --seed.
SEED_LIMIT = 2**63
#: The most episodes one measurement runs: gp.final_episodes, gp.validation_episodes, ...,
#: and the --episodes of evaluate and explain.
MAX_EPISODES = 1_000_000
#: The most episodes one recording holds: recording.best_episodes and replay's --episodes.
MAX_RECORDED_EPISODES = 100

#: The most numbers the episodes of one call of the engines may keep, 2 GiB of 8-byte
#: numbers (`episode_values`): each count may be within its bound and their product not.
MAX_VALUES = 1 << 28

#: The engines a scenario may run on.
ENGINES = ("kernel", "pymunk")


class ScenarioError(ValueError):
    """A scenario that cannot be used; the message is one line naming the file and key path."""


class _Strict(BaseModel):
    # No float key takes NaN or an infinity: each says "must be a finite number" for them.
    model_config = ConfigDict(extra="forbid", frozen=True, strict=True, allow_inf_nan=False)


class Interval(_Strict):
    """A closed interval [low, high] of one coordinate."""

    low: FiniteFloat
    high: FiniteFloat

    @model_validator(mode="before")
    @classmethod
    def _from_pair(cls, value: Any) -> Any:
        if isinstance(value, (list, tuple)):
            if len(value) != 2:
                raise ValueError("must be a pair [low, high]")
            return {"low": value[0], "high": value[1]}
        return value

    @model_validator(mode="after")
    def _ordered(self) -> Interval:
        if self.high < self.low:
            raise ValueError("high must be >= low")
        return self


class Region(_Strict):
    """An axis-aligned rectangle from which agents spawn uniformly at random."""

    x: Interval
    y: Interval


class FieldSize(_Strict):
    """The fenced field [0, width] x [0, height]; y points down."""

    width: PositiveFloat = 100.0
    height: PositiveFloat = 100.0


#: The sides a pen's entrance may open on; each the unit vector pointing out of the pen
#: through it (y points down).
ENTRANCES = {"bottom": (0.0, 1.0), "top": (0.0, -1.0), "left": (-1.0, 0.0), "right": (1.0, 0.0)}


class PenPlacement(_Strict):
    """The pen [x, x + size] x [y, y + size]; the side `entrance` (the paper's: bottom) is open,
    the other three fenced (docs/world.md#field-and-pen)."""

    x: NonNegativeFloat = 0.0
    y: NonNegativeFloat = 0.0
    size: PositiveFloat = 25.0
    entrance: Literal[tuple(ENTRANCES)] = "bottom"  # type: ignore[valid-type]

    @property
    def outward(self) -> tuple[float, float]:
        """The unit vector out of the pen through its entrance ((0, 1) for the paper's)."""
        return ENTRANCES[self.entrance]

    @property
    def centre(self) -> tuple[float, float]:
        """The pen's centre."""
        return self.x + self.size / 2.0, self.y + self.size / 2.0

    @property
    def entrance_midpoint(self) -> tuple[float, float]:
        """The midpoint of the open side ((x + size/2, y + size) for the paper's bottom entrance)."""
        (cx, cy), (ox, oy) = self.centre, self.outward
        x = self.x + self.size if ox > 0 else self.x if ox < 0 else cx
        y = self.y + self.size if oy > 0 else self.y if oy < 0 else cy
        return x, y

    @property
    def entrance_ends(self) -> tuple[tuple[float, float], tuple[float, float]]:
        """The open side's two ends, as a segment."""
        (ex, ey), (ox, oy), half = self.entrance_midpoint, self.outward, self.size / 2.0
        return (ex - oy * half, ey - ox * half), (ex + oy * half, ey + ox * half)

    def inner_sides(self, width: float, height: float) -> list[tuple[tuple[float, float], tuple[float, float]]]:
        """The pen's fenced sides that the field's fence does not provide, corner to corner,
        in the order right, left, top, bottom."""
        x0, y0, x1, y1 = self.x, self.y, self.x + self.size, self.y + self.size
        sides = {
            "right": ((x1, y0), (x1, y1)),
            "left": ((x0, y0), (x0, y1)),
            "top": ((x0, y0), (x1, y0)),
            "bottom": ((x0, y1), (x1, y1)),
        }
        on_fence = self.sides_on_fence(width, height)
        return [segment for side, segment in sides.items() if not on_fence[side] and side != self.entrance]

    def sides_on_fence(self, width: float, height: float) -> dict[str, bool]:
        """For each side of the pen, whether it lies on the field's fence."""
        return {
            "left": self.x == 0.0,
            "right": self.x + self.size == width,
            "top": self.y == 0.0,
            "bottom": self.y + self.size == height,
        }


#: The keys of one pen, which a pen with placements leaves at their defaults.
PLACEMENT_KEYS = ("x", "y", "size", "entrance")


class Pen(PenPlacement):
    """The pen (`x`, `y`, `size`, `entrance`), or with `placements` a list of pens, one drawn
    per episode from its random stream (docs/world.md#placements); the four keys are then
    left at their defaults."""

    placements: Annotated[list[PenPlacement], Field(min_length=1, max_length=1000)] | None = None

    @model_validator(mode="after")
    def _one_way(self) -> Pen:
        alone = PenPlacement()
        if self.placements is not None and any(getattr(self, key) != getattr(alone, key) for key in PLACEMENT_KEYS):
            raise ValueError("placements: give either placements or x, y, size and entrance, not both")
        return self

    def placement(self, index: int) -> Pen:
        """Pen `index` of the placements as a pen of its own (the pen itself without placements)."""
        if self.placements is None:
            return self
        return Pen.model_validate(self.placements[index].model_dump())


#: The largest flock a scenario may hold.
MAX_SHEEP = 10_000


#: The flock sizes `sheep.count` takes.
FLOCK_SIZES = CheckedBounds(ge=1, le=MAX_SHEEP)


class Sheep(_Strict):
    """The flock: how many, how fast, where they start (default: the field's right half)."""

    # One count, or [low, high]: a flock size drawn per episode (docs/world.md#flock-size).
    count: Annotated[int | tuple[int, int], FLOCK_SIZES] = 20
    v_max: PositiveFloat = 1.0
    spawn: Region | None = None

    @field_validator("count", mode="before")
    @classmethod
    def _count_range(cls, value: Any) -> Any:
        """One count, or a list [low, high] as the range it is: checked here, so that an
        error names `sheep.count` itself."""
        return count_or_range(value, FLOCK_SIZES)

    @property
    def count_range(self) -> tuple[int, int]:
        """The counts an episode's flock is drawn from, both included ([N, N] for one count)."""
        return self.count if isinstance(self.count, tuple) else (self.count, self.count)

    @property
    def most(self) -> int:
        """The largest flock any episode meets (the range's top): what the engines' arrays hold."""
        return self.count_range[1]


class Dogs(_Strict):
    """The dogs: how many, how fast, where they start (default: inside the pen), how far they
    see sheep (default None: the whole field, the paper's; docs/world.md#vision)."""

    count: Annotated[int, Field(ge=1, le=16)] = 1
    v_max: PositiveFloat = 3.0
    spawn: Region | None = None
    # One radius, or [low, high]: a radius drawn per episode (docs/world.md#vision).
    vision: PositiveFloat | tuple[PositiveFloat, PositiveFloat] | None = None

    @field_validator("vision", mode="before")
    @classmethod
    def _vision_range(cls, value: Any) -> Any:
        """One radius, a finite number above 0; or a list [low, high] as the range it is, each
        such a number, low <= high. Checked here, so that an error names `dogs.vision` itself."""
        if value is None:
            return value
        if not isinstance(value, (list, tuple)):  # a tuple: a validated scenario dumped
            if isinstance(value, bool) or not isinstance(value, (int, float)):
                raise ValueError(f"must be a valid number (got {value!r})")
            if not math.isfinite(value):
                raise ValueError(f"must be a finite number (got {value})")
            if value <= 0:
                raise ValueError("must be > 0")
            return float(value)
        numbers = len(value) == 2 and all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in value)
        if not numbers or not all(math.isfinite(v) and v > 0 for v in value):
            raise ValueError(f"a radius or [low, high], each a finite number above 0 (got {value})")
        if value[0] > value[1]:
            raise ValueError(f"the range [{value[0]:g}, {value[1]:g}] is reversed")
        return (float(value[0]), float(value[1]))

    @property
    def vision_range(self) -> tuple[float, float] | None:
        """The radii an episode's vision is drawn from ([R, R] for one radius); None: the whole field."""
        if self.vision is None:
            return None
        return self.vision if isinstance(self.vision, tuple) else (self.vision, self.vision)

    @property
    def sight(self) -> float | None:
        """The farthest any episode's dogs see (the range's top); None: the whole field."""
        return None if self.vision_range is None else self.vision_range[1]


class SheepProgram(_Strict):
    """A sheep program's part of the world (docs/world.md#sheep-program; this project, not the
    paper's): the cap on the magnitude of the force it adds to a sheep's, and the frame of
    its points (relative: each point minus the sheep's own position). Without a sheep
    program (`--sheep paper`, the default) neither matters."""

    max_force: PositiveFloat = 0.5
    frame: Literal["absolute", "relative"] = "relative"
    # What a sheep program may read, by terminal group (docs/world.md#sheep-program). Left out:
    # every group, but without `entrance` under `coevolution:` (real sheep do not know where
    # the pen is; a scenario that lists `entrance` there plays the escape game).
    senses: list[Literal[SHEEP_FEATURE_GROUPS]] | None = None  # type: ignore[valid-type]

    @model_validator(mode="after")
    def _distinct_senses(self) -> SheepProgram:
        if self.senses is not None and len(set(self.senses)) != len(self.senses):
            raise ValueError(f"senses: each group at most once (got {', '.join(self.senses)})")
        return self


class Forces(_Strict):
    """The paper's force parameters (section "Initial conditions")."""

    F_a: NonNegativeFloat = 0.1
    F_r: NonNegativeFloat = 0.05
    F_d: NonNegativeFloat = 5.0
    F_f: NonNegativeFloat = 1.0
    d_s: PositiveFloat = 20.0
    d_d: PositiveFloat = 30.0
    d_f: PositiveFloat = 5.0


class Simulation(_Strict):
    """Time stepping and the small random offset a fence reset adds."""

    dt: PositiveFloat = 1.0
    steps: Annotated[int, Field(gt=0, le=1_000_000)] = 500
    fence_jitter: NonNegativeFloat = 0.2


class Pymunk(_Strict):
    """Settings of the pymunk engine only: physics substeps per step and fence thickness."""

    substeps: Annotated[int, Field(ge=1, le=100)] = 5
    fence_radius: PositiveFloat = 0.7
    agent_radius: PositiveFloat = 0.1


class Strombom(_Strict):
    """The parameters of the `strombom` controller (docs/world.md#strombom). Each left out
    (None) takes its tuned value for the scenario's number of dogs (`controllers.strombom`);
    `spacing` (Strömbom's r_a) left out is where clustering balances; `detour` left out is
    on for a free-standing pen, one clear of every field fence."""

    spacing: PositiveFloat | None = None
    cohesion: PositiveFloat | None = None
    drive_distance: NonNegativeFloat | None = None
    collect_distance: NonNegativeFloat | None = None
    slow_radius: NonNegativeFloat | None = None
    slow_speed: Annotated[float, Field(gt=0, le=1)] | None = None
    gain: PositiveFloat | None = None
    damping: NonNegativeFloat | None = None
    entrance_depth: NonNegativeFloat | None = None
    funnel: Annotated[float, Field(gt=0, le=1)] | None = None
    detour: bool | None = None


# What the one-sided search does with these gp settings and coevolution does not (coevolve.py).
_ONE_SIDED = {
    "race": "race its fittest on more episodes",
    "restart_after": "restart a stalled population",
    "readable": "choose a readable dog",
    "tie_break": "break ties in fitness",
    "screen_episodes": "screen programs on part of the episodes",
}


class GP(_Strict):
    """The genetic program (docs/world.md#genetic-program)."""

    population: Annotated[int, Field(ge=2, le=1_000_000)] = 250
    generations: Annotated[int, Field(ge=1, le=100_000)] = 220
    p_mutation: Annotated[float, Field(ge=0, le=1)] = 0.05
    ramp_depth: Annotated[int, Field(ge=1, le=30)] = 5
    max_depth: Annotated[int, Field(ge=1, le=30)] = 10
    grow_leaf_probability: Annotated[float, Field(gt=0, le=1)] = 0.5
    functions: list[Literal[tuple(FUNCTIONS)]] = list(PAPER_FUNCTIONS)  # type: ignore[valid-type]
    constant_sigma: PositiveFloat = 10.0
    tournament_size: Annotated[int, Field(ge=1, le=1000)] = 2
    elites: Annotated[int, Field(ge=0, le=1_000_000)] = 1
    hall_of_fame: Annotated[int, Field(ge=1, le=1000)] = 10
    final_episodes: Annotated[int, Field(ge=1, le=MAX_EPISODES)] = 10_000
    # The run's best: the hall of fame and the last generation's fittest, each re-measured on
    # this many episodes, the best of them; 0: the hall of fame's first (the luckiest
    # 10-episode fitness, often far from the truest). The paper does not say how it chose.
    validation_episodes: Annotated[int, Field(ge=0, le=MAX_EPISODES)] = 1000
    # Search options beyond the paper's algorithm (docs/world.md#search-options); each
    # default is the paper's behaviour.
    shared_episodes: bool = False
    selection: Literal["tournament", "lexicase", "double_tournament", "lexicographic"] = "tournament"
    parsimony_size: Annotated[float, Field(ge=1, le=2)] = 1.4
    p_constant_mutation: Annotated[float, Field(ge=0, le=1)] = 0.0
    islands: Annotated[int, Field(ge=1, le=1000)] = 1
    migration_interval: Annotated[int, Field(ge=1, le=100_000)] = 10
    migrants: Annotated[int, Field(ge=0, le=1_000_000)] = 5
    # The run also writes its readable dog: the smallest program within one standard error
    # of the best on the validation episodes (docs/world.md#search-options).
    readable: bool = False
    # Racing: each generation's `race` fittest programs are measured on `race_episodes` more
    # episodes, and their fitness is their mean over all of theirs (docs/world.md#search-options).
    race: Annotated[int, Field(ge=0, le=1_000_000)] = 0
    race_episodes: Annotated[int, Field(ge=1, le=MAX_EPISODES)] = 40
    # Restarts: a population whose best training fitness has not risen for this many
    # generations starts again from a new initial population; 0: never.
    restart_after: Annotated[int, Field(ge=0, le=100_000)] = 0
    # Early stopping: the run ends once its validation curve (each generation's best on the
    # same `stop_episodes` validation starts) has not risen by more than `stop_min_delta`
    # for this many generations; 0: never, every run has `generations` generations.
    stop_after: Annotated[int, Field(ge=0, le=100_000)] = 0
    stop_episodes: Annotated[int, Field(ge=1, le=MAX_EPISODES)] = 200
    stop_min_delta: Annotated[float, Field(ge=0, le=1)] = 0.0
    # What decides between equal captured fractions wherever fitnesses compare (tournaments,
    # elites, hall of fame, migration): nothing, as in the paper, or `pen_time`, the share of
    # the sheep-steps spent in the pen, so that of two dogs that pen as many sheep the sooner wins.
    tie_break: Literal["none", "pen_time"] = "none"
    # Screening: every program meets the first `screen_episodes` of a generation's shared
    # starts, and only the fittest `screen_share` of them the rest too; 0: every program
    # meets them all (docs/world.md#search-options).
    screen_episodes: Annotated[int, Field(ge=0, le=100_000)] = 0
    screen_share: Annotated[float, Field(gt=0, le=1)] = 0.25
    # A size limit beside max_depth: no program is born with more nodes than this (the root
    # pair included); None: no limit, as in the paper.
    max_size: Annotated[int, Field(ge=3, le=1_000_000)] | None = None
    # A warm start: programs (as best.txt writes them) that take the places of the initial
    # population's first draws, and of a restart's (docs/world.md#search-options).
    initial_programs: list[Annotated[str, Field(min_length=1)]] = []

    @model_validator(mode="after")
    def _consistent(self) -> GP:
        if not self.functions:
            raise ValueError("functions: must name at least one function")
        if len(set(self.functions)) != len(self.functions):
            raise ValueError("functions: must not repeat a function")
        if self.ramp_depth > self.max_depth:
            raise ValueError("ramp_depth: must be <= max_depth")
        if len(self.initial_programs) > self.population:
            raise ValueError(f"initial_programs: {len(self.initial_programs)} programs, more than the population")
        if self.elites >= self.population:
            raise ValueError("elites: must be < population")
        if self.tournament_size > self.population // self.islands:
            raise ValueError("tournament_size: must be <= the population of an island")
        if self.p_mutation + self.p_constant_mutation > 1:
            raise ValueError("p_constant_mutation: p_mutation + p_constant_mutation must be <= 1")
        if self.selection == "lexicase" and not self.shared_episodes:
            raise ValueError("selection: lexicase compares episodes, so it needs shared_episodes: true")
        if self.readable and self.validation_episodes == 0:
            raise ValueError("readable: choosing the readable dog needs validation_episodes > 0")
        if self.screen_episodes and not self.shared_episodes:
            raise ValueError(
                "screen_episodes: screening compares programs on the same starts, so it needs shared_episodes: true"
            )
        self._drawable()
        if self.population % self.islands:
            raise ValueError(f"islands: must divide the population ({self.population})")
        if self.elites >= self.population // self.islands:
            raise ValueError("elites: must be < the population of an island")
        if self.migrants >= self.population // self.islands:
            raise ValueError("migrants: must be < the population of an island")
        return self

    def _drawable(self) -> None:
        """ValueError unless the initial population can be drawn (scenario/trees.py): its
        trees average at most MAX_MEAN_SIZE nodes, and with max_size, at least
        MIN_SHARE_WITHIN of them keep to it (the rest are drawn again)."""
        full, grown = (
            leaf_chances(self.ramp_depth, 0.0),
            leaf_chances(self.max_depth, self.grow_leaf_probability),
        )
        smallest = smallest_size(self.functions, full)
        if self.max_size is not None and self.max_size < smallest:
            raise ValueError(f"max_size: must be >= {smallest}, the smallest full tree of ramp_depth {self.ramp_depth}")
        for key, what, leaf, remedy in (
            ("ramp_depth", f"full trees of ramp_depth {self.ramp_depth}", full, "lower gp.ramp_depth"),
            (
                "max_depth",
                f"grown trees of max_depth {self.max_depth} (grow_leaf_probability {self.grow_leaf_probability})",
                grown,
                "lower gp.max_depth or raise gp.grow_leaf_probability",
            ),
        ):
            mean = mean_size(self.functions, leaf)
            if mean > MAX_MEAN_SIZE:
                raise ValueError(
                    f"{key}: the {what} average {mean:.3g} nodes with these functions, more than an initial "
                    f"tree may ({MAX_MEAN_SIZE:,}); {remedy}"
                )
            if self.max_size is None:
                continue
            share = share_within(tuple(self.functions), tuple(leaf), self.max_size)
            if share < MIN_SHARE_WITHIN:
                raise ValueError(
                    f"max_size: only {share:.2g} of the {what} have at most {self.max_size} nodes (they average "
                    f"{mean:.0f}), so drawing the initial population would take about {1 / max(share, 1e-300):.2g} "
                    f"draws a tree; raise gp.max_size or {remedy}"
                )


class Parallel(_Strict):
    """Where fitness evaluations run: this machine, or a Dask distributed cluster."""

    backend: Literal["local", "dask"] = "local"
    address: str | None = None

    @model_validator(mode="after")
    def _address(self) -> Parallel:
        if self.backend == "dask" and not self.address:
            raise ValueError("address: required when backend is dask")
        return self


class Coevolution(_Strict):
    """Sheep that evolve against the dogs (docs/world.md#coevolution; this project's): a
    population of sheep programs (docs/world.md#sheep-program) beside the dogs', each side
    measured against a sample of the other's champions. With `mode: sheep` only the sheep
    evolve, against the fixed dog `dog`."""

    mode: Literal["both", "sheep"] = "both"
    # The fixed dog of `mode: sheep`: a program file (relative to the current folder, as a
    # command's --controller) or a baseline's name.
    dog: Annotated[str, Field(min_length=1)] | None = None
    sheep_opponents: Annotated[int, Field(ge=1, le=50)] = 2
    dog_opponents: Annotated[int, Field(ge=1, le=50)] = 2
    hall_of_fame: Annotated[int, Field(ge=1, le=1000)] = 10
    # The sheep programs' population; None: gp.population, as many as the dogs'. Every sheep
    # program plays the generation's episodes, so a smaller one makes a generation cheaper.
    sheep_population: Annotated[int, Field(ge=2, le=100_000)] | None = None
    ciao_every: Annotated[int, Field(ge=1, le=100_000)] = 10
    ciao_episodes: Annotated[int, Field(ge=1, le=100_000)] = 200
    # What a sheep genome is (docs/world.md#sheep-coefficients): a sheep program, whose capped force
    # every free sheep adds to the paper's; or `forces`, the five coefficients of the sheep's
    # own forces (F_a, F_r, d_s, F_d, d_d), each within forces_spread of the scenario's
    # (0.5: from half to one and a half times it).
    sheep_genome: Literal["program", "forces"] = "program"
    forces_spread: Annotated[float, Field(gt=0, lt=1)] = 0.5
    # Every dog also meets the paper's sheep each generation, after its sheep opponents: an
    # anchor, so that the dogs do not forget the flock the world began with.
    paper_sheep: bool = False
    # This share of the sheep's offspring is drawn fresh each generation, as generation 0's
    # are (random immigrants): new escapes, once the sheep have converged on one the dogs beat.
    sheep_immigrants: Annotated[float, Field(ge=0, lt=1)] = 0.0

    @model_validator(mode="after")
    def _fixed_dog(self) -> Coevolution:
        if self.mode == "sheep" and self.dog is None:
            raise ValueError("dog: required with mode: sheep (the fixed dog program the sheep evolve against)")
        if self.mode == "both" and self.dog is not None:
            raise ValueError("dog: only with mode: sheep (with mode: both the dogs evolve too)")
        if self.mode == "sheep" and self.dog_opponents != 1:
            raise ValueError("dog_opponents: must be 1 with mode: sheep (the one fixed dog)")
        return self


class Recording(_Strict):
    """What evolution records: the best-of-generation replay every `every` generations."""

    every: Annotated[int, Field(ge=1, le=100_000)] = 10
    best_episodes: Annotated[int, Field(ge=1, le=MAX_RECORDED_EPISODES)] = 3


NAME = re.compile(r"[A-Za-z0-9_.-]+")


def _plain_file_name(name: str) -> str:
    """A scenario's name names folders (runs/<name>-..., sweeps/<name>): a plain file name,
    never a path (a separator) nor `.` or `..`, which would lead out of the folder."""
    if not NAME.fullmatch(name) or not name.strip("."):
        raise ValueError(
            f"must be a plain file name of letters, digits, '_', '.' and '-', not only dots (got {name!r})"
        )
    return name


class Scenario(_Strict):
    """One experiment, completely: world, agents, forces, engine, evaluation and evolution."""

    name: Annotated[str, Field(min_length=1), AfterValidator(_plain_file_name)] = "scenario"
    seed: Annotated[int, Field(ge=0, lt=SEED_LIMIT)] = 0
    engine: Literal[ENGINES] = "kernel"  # type: ignore[valid-type]
    episodes: Annotated[int, Field(ge=1, le=100_000)] = 10
    field: FieldSize = FieldSize()
    pen: Pen = Pen()
    sheep: Sheep = Sheep()
    dogs: Dogs = Dogs()
    forces: Forces = Forces()
    sheep_program: SheepProgram = SheepProgram()
    simulation: Simulation = Simulation()
    features: list[Literal[FEATURE_GROUPS]] = ["position", "nearest_free_sheep"]  # type: ignore[valid-type]
    steering_distance: NonNegativeFloat = 10.0
    # Two definitions the paper leaves open (docs/world.md#several-dogs): where the steering
    # ray starts, and which sheep the centre of mass averages.
    steering_anchor: Literal["entrance", "pen_centre"] = "entrance"
    centre_of_mass_over: Literal["free", "all"] = "free"
    # The points a dog sees as they are (the paper's), relative to the dog itself, or in the
    # pen's frame (docs/world.md#pen-frame), where its force is read too.
    feature_frame: Literal["absolute", "relative", "pen"] = "absolute"
    pymunk: Pymunk = Pymunk()
    strombom: Strombom = Strombom()
    gp: GP = GP()
    parallel: Parallel = Parallel()
    recording: Recording = Recording()
    # None: the dogs evolve against the paper's sheep, the paper's experiment.
    coevolution: Coevolution | None = None
    # Fences and obstacles inside the field (docs/world.md#fences-and-obstacles), and how far
    # the paths round them keep from their corners (docs/world.md#paths).
    fences: Annotated[list[Fence], Field(max_length=MAX_SEGMENTS)] = []
    obstacles: Annotated[list[Obstacle], Field(max_length=MAX_SEGMENTS)] = []
    # Obstacles drawn at random: a numbered set of layouts, one chosen per episode
    # (docs/world.md#drawn-layouts).
    drawn_obstacles: DrawnObstacles | None = None
    path_margin: PositiveFloat = 2.0

    @model_validator(mode="after")
    def _geometry(self) -> Scenario:
        width, height = self.field.width, self.field.height
        placements = self.pen.placements
        for index, pen in enumerate(self.pens):
            key = "pen" if placements is None else f"pen.placements.{index}"
            if pen.x + pen.size > width or pen.y + pen.size > height:
                raise _KeyedValueError(key, "must lie inside the field")
            if pen.sides_on_fence(width, height)[pen.entrance]:
                raise _KeyedValueError(
                    f"{key}.entrance",
                    f"the pen's {pen.entrance} side lies on the field's fence: the entrance must face the field",
                )
            for other, earlier in enumerate(self.pens[:index]):
                if _overlaps_pen(_square(earlier), pen):
                    raise _KeyedValueError(key, f"overlaps pen.placements.{other}")
            if self.sheep.spawn is None and default_sheep_region(self.field, pen) is None:
                what = "the pen" if placements is None else key
                raise _KeyedValueError(
                    "sheep.spawn", f"{what} meets both halves of the field either way: give a region"
                )
            sheep_spawn, dog_spawn = self.sheep_spawn_of(pen), self.dog_spawn_of(pen)
            for region_key, region in (("sheep.spawn", sheep_spawn), ("dogs.spawn", dog_spawn)):
                if region.x.low < 0 or region.x.high > width or region.y.low < 0 or region.y.high > height:
                    raise _KeyedValueError(region_key, "must lie inside the field")
            if _overlaps_pen(sheep_spawn, pen):
                where = "the pen" if placements is None else key
                raise _KeyedValueError("sheep.spawn", f"sheep must not spawn inside {where}")
            if self.simulation.fence_jitter >= min(width, height, pen.size) / 2:
                raise _KeyedValueError("simulation.fence_jitter", "must be smaller than half the pen and field")
        if not self.features:
            raise _KeyedValueError("features", "must list at least one feature group")
        if len(set(self.features)) != len(self.features):
            raise _KeyedValueError("features", "must not repeat a feature group")
        if "other_dogs" in self.features and self.dogs.count < 2:
            raise _KeyedValueError("features", "other_dogs needs at least 2 dogs")
        if self.gp.screen_episodes >= self.episodes:
            raise _KeyedValueError("gp.screen_episodes", f"must be < episodes ({self.episodes}), or 0 for no screening")
        if self.coevolution is not None:
            if self.gp.selection == "lexicase":
                raise _KeyedValueError("gp.selection", "lexicase compares episodes; coevolution selects by tournament")
            if self.gp.islands > 1:
                raise _KeyedValueError("gp.islands", "coevolution runs one population a side: give 1")
            if self.gp.stop_after:
                raise _KeyedValueError(
                    "gp.stop_after", "coevolution has no validation curve (its opponents change): give 0"
                )
            for key, what in _ONE_SIDED.items():
                default = GP.model_fields[key].default
                if getattr(self.gp, key) != default:
                    shown = str(default).lower()  # as YAML writes it: 0, false
                    raise _KeyedValueError(f"gp.{key}", f"coevolution does not {what}: give {shown}")
            sheep_population = self.coevolution.sheep_population
            if sheep_population is not None and sheep_population <= max(self.gp.elites, self.gp.tournament_size - 1):
                raise _KeyedValueError(
                    "coevolution.sheep_population",
                    f"must be above gp.elites ({self.gp.elites}) and at least gp.tournament_size "
                    f"({self.gp.tournament_size})",
                )
            anchored = self.coevolution.paper_sheep  # the paper's sheep take one of each dog's turns
            for key, population, named, turns in (
                ("sheep_opponents", sheep_population or self.gp.population, "the sheep's population", anchored),
                ("dog_opponents", self.gp.population, "gp.population", False),
            ):
                most = min(population, self.episodes - turns)
                if getattr(self.coevolution, key) > most:
                    episodes = "episodes less the paper's sheep" if turns else "episodes"
                    raise _KeyedValueError(
                        f"coevolution.{key}",
                        f"must be at most {named} and {episodes} ({most}): each individual meets its "
                        "opponents in turn on the generation's episodes",
                    )
        return self

    @model_validator(mode="after")
    def _fences_and_obstacles(self) -> Scenario:
        """Fences and obstacles lie in the field, clear of every pen, its entrance's apron and
        each other (obstacles), and leave every spawn region room (docs/world.md#fences-and-obstacles)."""
        width, height = self.field.width, self.field.height
        if sum(len(obstacle.points) for obstacle in self.obstacles) + len(self.fences) > MAX_SEGMENTS:
            raise _KeyedValueError("obstacles", f"fences and obstacle sides must number at most {MAX_SEGMENTS}")
        for index, fence in enumerate(self.fences):
            for end, point in (("from", fence.start), ("to", fence.to)):
                if outside_field([point], width, height) is not None:
                    raise _KeyedValueError(f"fences.{index}.{end}", f"{point} lies outside the field")
        for index, obstacle in enumerate(self.obstacles):
            corner = outside_field(obstacle.points, width, height)
            if corner is not None:
                raise _KeyedValueError(
                    f"obstacles.{index}.points.{corner}", f"{obstacle.points[corner]} lies outside the field"
                )
            for other, earlier in enumerate(self.obstacles[:index]):
                if polygons_overlap(earlier.corners, obstacle.corners):
                    raise _KeyedValueError(f"obstacles.{index}", f"overlaps obstacles.{other}")
        placements = self.pen.placements
        for p, pen in enumerate(self.pens):
            where = "the pen" if placements is None else f"pen.placements.{p}"
            keep_clear = (("", pen_area(pen)), (" entrance's apron", entrance_apron(pen)))
            for index, fence in enumerate(self.fences):
                for what, area in keep_clear:
                    if segment_meets_open_rectangle(fence.segment, *area):
                        raise _KeyedValueError(f"fences.{index}", f"crosses {where}{what}")
            for index, obstacle in enumerate(self.obstacles):
                for what, area in keep_clear:
                    if polygon_meets_rectangle(obstacle.corners, *area):
                        raise _KeyedValueError(f"obstacles.{index}", f"lies over {where}{what}")
            for key, region in (("sheep.spawn", self.sheep_spawn_of(pen)), ("dogs.spawn", self.dog_spawn_of(pen))):
                box = region.x.low, region.y.low, region.x.high, region.y.high
                area = (box[2] - box[0]) * (box[3] - box[1])
                covered = sum(clipped_area(obstacle.corners, *box) for obstacle in self.obstacles)
                if self.obstacles and covered > (1.0 - MIN_CLEAR_SPAWN) * area:
                    raise _KeyedValueError(
                        key,
                        f"obstacles cover {covered / area:.0%} of it ({where}); at least "
                        f"{MIN_CLEAR_SPAWN:.0%} must be clear to spawn in",
                    )
        for index, fence in enumerate(self.fences):
            for other, obstacle in enumerate(self.obstacles):
                if any(segments_meet(fence.segment, side) for side in obstacle.segments):
                    raise _KeyedValueError(
                        f"fences.{index}", f"meets obstacles.{other}: an obstacle's sides are fences"
                    )
        return self

    @model_validator(mode="after")
    def _drawn_layouts(self) -> Scenario:
        """Every drawn layout can be drawn (docs/world.md#drawn-layouts), and in every world,
        each pen with each layout, a path reaches the entrance from every part of sheep.spawn."""
        drawn = self.drawn_obstacles
        if drawn is not None:
            sides = sum(len(obstacle.points) for obstacle in self.obstacles) + len(self.fences)
            if sides + 4 * drawn.count_range[1] + 2 * drawn.wall_range[1] > MAX_SEGMENTS:
                raise _KeyedValueError(
                    "drawn_obstacles.count",
                    f"fences and obstacle sides, drawn ones among them, must number at most {MAX_SEGMENTS}",
                )
            shorter, passage = min(self.field.width, self.field.height), 2.0 * self.path_margin
            if drawn.wall_range[1] and drawn.opening[1] >= shorter:
                raise _KeyedValueError(
                    "drawn_obstacles.opening", f"must be narrower than the field's shorter side ({shorter:g})"
                )
            if drawn.wall_range[1] and drawn.opening[0] <= passage:
                raise _KeyedValueError(
                    "drawn_obstacles.opening",
                    f"must be wider than twice path_margin ({passage:g}), or no path goes through it",
                )
            try:
                _ = self.layouts  # drawn here, so that a layout that cannot be drawn is refused
            except LayoutError as error:
                raise _KeyedValueError("drawn_obstacles", str(error)) from None
            for p, pen in enumerate(self.pens):
                if drawn.wall_range[1] and not any(layout.fences for layout in self._layouts_of(pen)):
                    where = "the pen" if self.pen.placements is None else f"pen.placements.{p}"
                    raise _KeyedValueError(
                        "drawn_obstacles.walls",
                        f"no layout of {where} has room for a wall clear of the pen, its entrance's apron "
                        "and the spawn regions; give a smaller gap or smaller spawn regions",
                    )
        if self.fences or self.obstacles or drawn is not None:
            for world in range(self.world_count):
                placed = self.placed(world)
                point = unreachable_from(placed, build_sight(placed, placed.fences_inside()))
                if point is not None:
                    raise _KeyedValueError(
                        self._world_key(world),
                        f"no path reaches its entrance from ({point[0]:g}, {point[1]:g}) in sheep.spawn, "
                        "round the fences and obstacles",
                    )
        return self

    def _world_key(self, world: int) -> str:
        """The key that names world `world` in a message: its drawn layout, or its pen."""
        if self.drawn_obstacles is not None:
            return f"drawn_obstacles.layout {self.layout_number(world)}"
        return "pen" if self.pen.placements is None else f"pen.placements.{world}"

    @property
    def layout_count(self) -> int:
        """How many obstacle layouts an episode may meet (1 without drawn_obstacles)."""
        return 1 if self.drawn_obstacles is None else self.drawn_obstacles.layouts

    @property
    def world_count(self) -> int:
        """How many worlds an episode may meet: each pen with each drawn layout."""
        return len(self.pens) * self.layout_count

    @property
    def draws_world(self) -> bool:
        """Whether an episode's first draw chooses its world (docs/world.md#placements)."""
        return self.pen.placements is not None or self.drawn_obstacles is not None

    @property
    def layouts(self) -> tuple[Layout, ...]:
        """The drawn obstacles of each world, in the worlds' order (none without
        drawn_obstacles): for each pen, its layouts, each clear of that pen, its apron and its
        spawn regions; drawn once per process (`layouts.layouts`)."""
        if self.drawn_obstacles is None:
            return ()
        return tuple(layout for pen in self.pens for layout in self._layouts_of(pen))

    def _layouts_of(self, pen: Pen) -> tuple[Layout, ...]:
        """The drawn layouts of `pen`, each clear of it, its apron and its spawn regions."""
        assert self.drawn_obstacles is not None
        keep_clear = [box_corners(*pen_area(pen)), box_corners(*entrance_apron(pen))]
        for region in (self.sheep_spawn_of(pen), self.dog_spawn_of(pen)):
            keep_clear.append(box_corners(region.x.low, region.y.low, region.x.high, region.y.high))
        fences = [fence.segment for fence in self.fences]
        fixed = [obstacle.corners for obstacle in self.obstacles]
        return layouts(self.drawn_obstacles, self.field.width, self.field.height, keep_clear, fences, fixed)

    def own_fences(self) -> list[tuple[tuple[float, float], tuple[float, float]]]:
        """The `fences` that do not lie along the field's fence: one that does is part of that
        fence, which the world holds once (docs/world.md#fences-and-obstacles)."""
        w, h = self.field.width, self.field.height

        def along(a: tuple[float, float], b: tuple[float, float]) -> bool:
            return (a[0] == b[0] and a[0] in (0.0, w)) or (a[1] == b[1] and a[1] in (0.0, h))

        return [fence.segment for fence in self.fences if not along(*fence.segment)]

    def fences_inside(self) -> list[tuple[tuple[float, float], tuple[float, float]]]:
        """Every fence inside the field but the obstacles' sides: the pen's inner sides (the
        first placement's, with placements), then the scenario's own fences."""
        return self.pens[0].inner_sides(self.field.width, self.field.height) + self.own_fences()

    @model_validator(mode="after")
    def _sizes(self) -> Scenario:
        # What one generation, the final measurement and one recording keep, each in one call.
        for key, episodes, recorded in (
            ("gp.population", self.gp.population * self.episodes, False),
            ("gp.final_episodes", self.gp.final_episodes, False),
            ("recording.best_episodes", self.recording.best_episodes, True),
        ):
            message = self.too_many_values(episodes, recorded)
            if message and key == "gp.population":
                message = f"a generation, {self.gp.population:,} programs on {self.episodes:,} episodes each: {message}"
            if message:
                raise _KeyedValueError(key, message)
        return self

    def too_many_values(self, episodes: int, recorded: bool = False) -> str | None:
        """Why `episodes` episodes (`recorded`: with every frame) cannot run in one call of
        the engines, if they would keep more than MAX_VALUES numbers; None if they can."""
        sheep, dogs, steps = self.sheep.most, self.dogs.count, self.simulation.steps
        frames = (steps + 1) * (sheep + 2 * dogs) * 2 if recorded else 0  # positions and velocities
        values = episodes * (sheep + 1 + frames)  # when each sheep was captured, and the pen drawn
        if values <= MAX_VALUES:
            return None
        what = f"{episodes:,} episodes{' recorded' if recorded else ''} of {sheep:,} sheep"
        return f"{what} over {steps:,} steps would keep {values:,} numbers in memory, more than {MAX_VALUES:,}"

    @property
    def pens(self) -> list[Pen]:
        """Every pen an episode may meet: the pen, or each of its placements."""
        pen = self.pen
        return [pen] if pen.placements is None else [pen.placement(i) for i in range(len(pen.placements))]

    def placed(self, world: int) -> Scenario:
        """World `world` as a scenario of its own (itself without placements and drawn
        obstacles): pen `world // layout_count` of the placements as its one pen, and its drawn
        layout's obstacles and walls (`layouts[world]`) after its own obstacles and fences
        (docs/world.md#placements)."""
        if not self.draws_world:
            return self
        pen, layout = divmod(world, self.layout_count)
        update: dict[str, Any] = {"pen": self.pen.placement(pen)}
        if self.drawn_obstacles is not None:
            drawn = self._layouts_of(self.pens[pen])[layout]
            update |= {
                "obstacles": [*self.obstacles, *drawn.obstacles],
                "fences": [*self.fences, *drawn.fences],
                "drawn_obstacles": None,
            }
        return self.model_copy(update=update)

    def layout_number(self, world: int) -> int | None:
        """The number of the drawn layout world `world` holds (its stream's seed); None
        without drawn_obstacles."""
        drawn = self.drawn_obstacles
        return None if drawn is None else drawn.number(world % self.layout_count)

    def drawn(self, world: int, flock: int) -> Scenario:
        """The world of one episode's draws: world `world` (`placed`: its pen and drawn
        layout) and a flock of `flock` sheep (docs/world.md#flock-size), for drawing that episode."""
        placed = self.placed(world)
        if placed.sheep.count == flock:
            return placed
        return placed.model_copy(update={"sheep": placed.sheep.model_copy(update={"count": flock})})

    @property
    def sheep_spawn(self) -> Region:
        """Where sheep start: the scenario's region, else `default_sheep_region` (for the
        paper's pen the field's right half, docs/world.md#spawn); with placements, the
        first's."""
        return self.sheep_spawn_of(self.pens[0])

    @property
    def dog_spawn(self) -> Region:
        """Where dogs start: the scenario's region, else anywhere inside the pen
        (docs/world.md#spawn); with placements, the first's."""
        return self.dog_spawn_of(self.pens[0])

    def sheep_spawn_of(self, pen: Pen) -> Region:
        """Where sheep start when the pen is `pen`."""
        if self.sheep.spawn is not None:
            return self.sheep.spawn
        region = default_sheep_region(self.field, pen)
        assert region is not None, "refused by the geometry check"
        return region

    def dog_spawn_of(self, pen: Pen) -> Region:
        """Where dogs start when the pen is `pen`."""
        if self.dogs.spawn is not None:
            return self.dogs.spawn
        return _square(pen)

    @property
    def sheep_senses(self) -> list[str]:
        """The terminal groups a sheep program may read: `sheep_program.senses`, or by default
        every group, less the pen's entrance under `coevolution:` (docs/world.md#sheep-program)."""
        if self.sheep_program.senses is not None:
            return list(self.sheep_program.senses)
        return list(COEVOLUTION_SENSES if self.coevolution is not None else SHEEP_FEATURE_GROUPS)

    def feature_names(self) -> list[str]:
        """The terminal names a controller may read, in the order docs/world.md#dog-features lists them."""
        return [feature.name for feature in enabled_features(self)]

    def resolved(self) -> dict[str, Any]:
        """Every setting, defaults included, as plain data (what `scenario.yaml` in a run holds)."""
        data = self.model_dump(mode="json")
        if self.pen.placements is not None:  # the regions follow the pen drawn
            return data
        data["sheep"]["spawn"] = self.sheep_spawn.model_dump(mode="json")
        data["dogs"]["spawn"] = self.dog_spawn.model_dump(mode="json")
        for region in (data["sheep"]["spawn"], data["dogs"]["spawn"]):
            for axis in ("x", "y"):
                region[axis] = [region[axis]["low"], region[axis]["high"]]
        return data

    def with_overrides(self, **changes: Any) -> Scenario:
        """A copy with some top-level or dotted keys changed (`gp.population=10`), re-validated."""
        data = self.model_dump(mode="python", exclude_none=True)
        for dotted, value in changes.items():
            target = data
            *parents, leaf = dotted.split(".")
            for depth, part in enumerate(parents):
                target = target.setdefault(part, {})
                if not isinstance(target, dict):
                    key = ".".join(parents[: depth + 1])
                    raise ScenarioError(
                        f"<overrides>: {key}: is a value, it has no key {parents[depth + 1 :] or leaf!r}".replace(
                            "['", "'"
                        ).replace("']", "'")
                    )
            target[leaf] = value
        return parse_scenario(data, source="<overrides>")


def int_bounds(model: type[BaseModel], key: str) -> tuple[int, int]:
    """The least and the greatest value the integer key `key` of `model` takes, as its Field says."""
    found = {}
    for constraint in model.model_fields[key].metadata:  # annotated_types' Ge, Gt, Le, Lt
        found.update(
            {name: getattr(constraint, name) for name in ("ge", "gt", "le", "lt") if hasattr(constraint, name)}
        )
    least = found["ge"] if "ge" in found else found["gt"] + 1
    most = found["le"] if "le" in found else found["lt"] - 1
    return least, most


class _KeyedValueError(ValueError):
    """A geometry error raised after field validation, carrying its own key path."""

    def __init__(self, key: str, message: str) -> None:
        super().__init__(f"{key}: {message}")


def default_sheep_region(field: FieldSize, pen: PenPlacement) -> Region | None:
    """The sheep's default region (docs/world.md#spawn): a half of the field clear of the pen.

    The field is cut in two by the line through its centre parallel to the entrance's axis
    (x = W/2 for a bottom or top entrance), and if exactly one half is clear of the pen,
    that half is the region: for the paper's pen, the right half. Otherwise the same with
    the other line (y = H/2). None if the pen overlaps both halves both ways.
    """
    width, height = field.width, field.height
    vertical_cut = (
        Region(x=Interval(low=width / 2, high=width), y=Interval(low=0.0, high=height)),
        Region(x=Interval(low=0.0, high=width / 2), y=Interval(low=0.0, high=height)),
    )
    horizontal_cut = (
        Region(x=Interval(low=0.0, high=width), y=Interval(low=height / 2, high=height)),
        Region(x=Interval(low=0.0, high=width), y=Interval(low=0.0, high=height / 2)),
    )
    cuts = (vertical_cut, horizontal_cut) if pen.outward[0] == 0.0 else (horizontal_cut, vertical_cut)
    for halves in cuts:
        clear = [half for half in halves if not _overlaps_pen(half, pen)]
        if len(clear) == 1:
            return clear[0]
    return None


#: The share of a spawn region that must lie outside every obstacle (docs/world.md#spawn):
#: agents are drawn again until clear, so a region almost covered would take long to fill.
MIN_CLEAR_SPAWN = 0.01


def pen_area(pen: PenPlacement) -> tuple[float, float, float, float]:
    """The pen's square as (x0, y0, x1, y1)."""
    return pen.x, pen.y, pen.x + pen.size, pen.y + pen.size


def entrance_apron(pen: PenPlacement) -> tuple[float, float, float, float]:
    """The square the pen's size wide and half of it deep in front of the entrance, which
    fences and obstacles must leave open (docs/world.md#fences-and-obstacles), as (x0, y0, x1, y1)."""
    (a, b), (ox, oy), depth = pen.entrance_ends, pen.outward, pen.size / 2.0
    xs = (a[0], b[0], a[0] + ox * depth, b[0] + ox * depth)
    ys = (a[1], b[1], a[1] + oy * depth, b[1] + oy * depth)
    return min(xs), min(ys), max(xs), max(ys)


def _square(pen: PenPlacement) -> Region:
    """The pen's square as a region."""
    return Region(x=Interval(low=pen.x, high=pen.x + pen.size), y=Interval(low=pen.y, high=pen.y + pen.size))


def _overlaps_pen(region: Region, pen: PenPlacement) -> bool:
    return (
        region.x.low < pen.x + pen.size
        and region.x.high > pen.x
        and region.y.low < pen.y + pen.size
        and region.y.high > pen.y
    )


_PLAIN_WORDS = (
    ("Input should be ", "must be "),
    ("greater than or equal to ", ">= "),
    ("less than or equal to ", "<= "),
    ("greater than ", "> "),
    ("less than ", "< "),
)
_KEYED_MESSAGE = re.compile(r"^([A-Za-z_][A-Za-z0-9_.]*): (.*)$")


def _describe(error: ValidationError) -> str:
    """The first validation error as `key.path: message`."""
    first = error.errors()[0]
    location = ".".join(str(part) for part in first["loc"])
    message = "unknown key" if first["type"] == "extra_forbidden" else first["msg"]
    message = message.removeprefix("Value error, ")
    for pydantic_words, ours in _PLAIN_WORDS:
        message = message.replace(pydantic_words, ours)
    if first["type"].endswith(("_type", "_parsing", "literal_error", "finite_number")):
        message = f"{message} (got {_SHOWN.repr(first['input'])}){_number_hint(first['input'])}"
    keyed = _KEYED_MESSAGE.match(message)
    if keyed:  # a model validator named the key inside its own section
        location = ".".join(part for part in (location, keyed.group(1)) if part)
        message = keyed.group(2)
    return f"{location}: {message}" if location else message


# A value in a message, cut short: a large list (or an alias repeated many times) is not
# written out whole.
_SHOWN = reprlib.Repr()
_SHOWN.maxlevel, _SHOWN.maxlist, _SHOWN.maxdict, _SHOWN.maxstring, _SHOWN.maxother = 2, 6, 6, 60, 60


def _number_hint(value: Any) -> str:
    """How to write `value` as a YAML number, when it is text that Python reads as a number
    with an exponent but YAML 1.1 does not (`1.0e300`, `1e+3`); nothing for anything else."""
    if not isinstance(value, str):
        return ""
    try:
        number = float(value)
    except ValueError:
        return ""
    if not re.fullmatch(r"\s*[-+]?[\d_]*\.?\d*[eE][-+]?\d+\s*", value):
        return ""
    return (
        ": YAML reads this as text (a number with an exponent needs a dot and a signed exponent); "
        f"write {_yaml_number(number)}"
    )


def _yaml_number(number: float) -> str:
    """`number` as YAML 1.1 reads a float: with a dot, and a sign on its exponent (1.0e+300)."""
    mantissa, exponent, power = repr(number).partition("e")  # repr's exponent has its sign
    if not exponent:
        return mantissa
    return f"{mantissa if '.' in mantissa else mantissa + '.0'}e{power}"


NOT_A_MAPPING = "the scenario must be a mapping of keys to values"


def parse_scenario(data: Any, source: str = "<scenario>") -> Scenario:
    """Validate plain data (as loaded from YAML) into a Scenario; raise ScenarioError if invalid.

    `extends` is refused here: it names a file relative to the file that says it, so only
    load_scenario resolves it.
    """
    if data is None:
        data = {}
    if not isinstance(data, dict):
        raise ScenarioError(f"{source}: {NOT_A_MAPPING}")
    if "extends" in data:
        raise ScenarioError(f"{source}: extends: only allowed in a scenario file (read it with load_scenario)")
    try:
        return Scenario.model_validate(data)
    except ValidationError as error:
        raise ScenarioError(f"{source}: {_describe(error)}") from None
