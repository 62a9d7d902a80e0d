# A world of the three dogs suite (docs/results/generalisation.md): the pen against the middle of the left fence, open to the right.
# Otherwise the shipped three-dogs world; Strömbom keeps the schema's parameters (the one rule).
# changes: dogs.spawn.y, pen.entrance, pen.y
extends: ../../three_dogs.yaml
name: suite_three_dogs_left_fence
pen:
  x: 0.0
  y: 37.5
  entrance: right
