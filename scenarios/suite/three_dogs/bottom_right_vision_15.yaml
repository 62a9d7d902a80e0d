# A world of the three dogs suite (docs/results/generalisation.md): the pen in the bottom-right corner, open upwards; dogs that see 15.
# Otherwise the shipped three-dogs world; Strömbom keeps the schema's parameters (the one rule).
# changes: dogs.spawn.x, dogs.spawn.y, dogs.vision, pen.entrance, pen.x, pen.y, sheep.spawn.x
extends: ../../three_dogs.yaml
name: suite_three_dogs_bottom_right_vision_15
pen:
  x: 75.0
  y: 75.0
  entrance: top
dogs:
  vision: 15.0
