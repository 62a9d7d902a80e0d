"""The random streams of a run: which episode starts each kind of measurement meets.

Every episode's seed is drawn from (the run's seed, a stream number) by
`shepherd_pymunk.world.rng.episode_seeds`. Generation g of a run uses stream
`generation_stream(g)`, so every generation (the re-evaluated elite included) meets new
starts; choosing the run's best among its candidates uses VALIDATION_STREAM, its final
re-measure FINAL_STREAM, and the replays in a run's recordings REPLAY_STREAM: none meets a
start that evolution or another of them has seen (docs/world.md#fitness). Tuning a
hand-designed controller's parameters (python -m evolution.study tune-strombom) uses TUNING_STREAM, so that
the 10,000 episodes it is then measured on are not the ones it was tuned on. A pruned program
(`explain --prune`) and its original are measured on PRUNING_STREAM, apart from the episodes
the pruning watched. A coevolution run's CIAO table of champions (runs/measures.py) uses
CIAO_STREAM. Choosing a run's readable dog (readable.py) watches the programs it prunes on
READABLE_WATCH_STREAM and measures the candidates the run did not validate on READABLE_STREAM.
With `gp.race`, generation g's fittest are measured again on `race_stream(g)`. With
`gp.stop_after`, every generation's best is measured on the same starts of STOP_STREAM.
"""

from __future__ import annotations

EVOLUTION_STREAM = 1_000
FINAL_STREAM = 2**40
VALIDATION_STREAM = 2**40 + 1
REPLAY_STREAM = 2**40 + 2
TUNING_STREAM = 2**40 + 3
PRUNING_STREAM = 2**40 + 4
CIAO_STREAM = 2**40 + 5
READABLE_WATCH_STREAM = 2**40 + 6
READABLE_STREAM = 2**40 + 7
STOP_STREAM = 2**40 + 8


RACE_STREAM = 2**41


def generation_stream(generation: int) -> int:
    """The stream of generation `generation`'s fitness episodes."""
    return EVOLUTION_STREAM + generation


def race_stream(generation: int) -> int:
    """The stream of the episodes on which generation `generation`'s fittest are raced (`gp.race`)."""
    return RACE_STREAM + generation
