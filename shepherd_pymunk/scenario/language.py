"""The programs' vocabulary: the functions a tree may use with their arities, its root, and
the noise leaf (docs/world.md#genetic-program). The scenario names functions from it; the
encoding (`controllers.program`), the simplifier and DEAP's primitive set read it."""

from __future__ import annotations

#: name -> arity of every function a program may use below its root.
FUNCTIONS: dict[str, int] = {"add": 2, "sub": 2, "mul": 2, "div": 2, "neg": 1, "qif": 4}
#: The paper's function set, the default of `gp.functions`.
PAPER_FUNCTIONS = ("add", "sub", "mul", "div", "neg", "qif")
#: The root of every tree: the dog's force (force_x, force_y).
ROOT = "pair"
ROOT_ARITY = 2
#: A leaf that draws U(-NOISE_HALF_WIDTH, NOISE_HALF_WIDTH) from the episode's stream each time
#: it is evaluated (not in a qif branch that is not taken); only the rand-dog baseline uses it,
#: evolution never does.
NOISE = "uniform_noise"
NOISE_HALF_WIDTH = 0.5
