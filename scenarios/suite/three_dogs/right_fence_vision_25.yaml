# A world of the three dogs suite (docs/results/generalisation.md): the pen against the middle of the right fence, open to the left; dogs that see 25.
# Otherwise the shipped three-dogs world; Strömbom keeps the schema's parameters (the one rule).
# changes: dogs.spawn.x, dogs.spawn.y, dogs.vision, pen.entrance, pen.x, pen.y, sheep.spawn.x
extends: ../../three_dogs.yaml
name: suite_three_dogs_right_fence_vision_25
pen:
  x: 75.0
  y: 37.5
  entrance: left
dogs:
  vision: 25.0
