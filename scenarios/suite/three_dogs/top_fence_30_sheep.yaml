# A world of the three dogs suite (docs/results/generalisation.md): the pen against the middle of the top fence, open downwards, a flock of 30.
# Otherwise the shipped three-dogs world; Strömbom keeps the schema's parameters (the one rule).
# changes: dogs.spawn.x, pen.x, sheep.count, sheep.spawn.x, sheep.spawn.y
extends: ../../three_dogs.yaml
name: suite_three_dogs_top_fence_30_sheep
pen:
  x: 37.5
  y: 0.0
sheep:
  count: 30
