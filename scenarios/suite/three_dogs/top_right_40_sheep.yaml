# A world of the three dogs suite (docs/results/generalisation.md): the pen in the top-right corner, open to the left, a flock of 40.
# Otherwise the shipped three-dogs world; Strömbom keeps the schema's parameters (the one rule).
# changes: dogs.spawn.x, pen.entrance, pen.x, sheep.count, sheep.spawn.x, sheep.spawn.y
extends: ../../three_dogs.yaml
name: suite_three_dogs_top_right_40_sheep
pen:
  x: 75.0
  y: 0.0
  entrance: left
sheep:
  count: 40
