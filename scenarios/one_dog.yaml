# The paper's one-dog experiment: 20 sheep, one dog that sees its own position and the
# nearest free sheep; population 250, 220 generations, 10 episodes per fitness.
# Every setting not written here is the paper's default (see shepherd_pymunk/scenario.py).
name: one_dog
