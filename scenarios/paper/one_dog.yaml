# The paper's one-dog experiment, exactly (docs/world.md#genetic-program): 20 sheep, one dog
# that sees its own position and the nearest free sheep; population 250, 220 generations,
# each individual on 10 episodes of its own, binary tournaments, the paper's six functions.
# Every setting not written here is the paper's, the schema's default
# (shepherd_pymunk/scenario/schema.py). `python -m evolution.paper` reproduces the paper with it.
name: paper_one_dog
