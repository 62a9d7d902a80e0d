# A world of the three dogs suite (docs/results/generalisation.md): a free-standing pen in the field's centre, open at the bottom, the sheep in the strip x 70-100; dogs that see 40, a flock of 15.
# Otherwise the shipped three-dogs world; Strömbom keeps the schema's parameters (the one rule).
# changes: dogs.spawn.x, dogs.spawn.y, dogs.vision, pen.x, pen.y, sheep.count, sheep.spawn.x
extends: ../../three_dogs.yaml
name: suite_three_dogs_centre_open_down_vision_40
pen:
  x: 37.5
  y: 37.5
  entrance: bottom
sheep:
  spawn:
    x:
    - 70.0
    - 100.0
    y:
    - 0.0
    - 100.0
  count: 15
dogs:
  vision: 40.0
