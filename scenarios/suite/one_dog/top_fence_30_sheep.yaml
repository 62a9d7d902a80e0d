# A world of the one dog suite (docs/results/generalisation.md): the pen against the middle of the top fence, open downwards, a flock of 30.
# Otherwise the shipped one-dog world; Strömbom keeps the schema's parameters (the one rule).
# changes: dogs.spawn.x, pen.x, sheep.count, sheep.spawn.x, sheep.spawn.y
extends: ../../one_dog.yaml
name: suite_one_dog_top_fence_30_sheep
pen:
  x: 37.5
  y: 0.0
sheep:
  count: 30
