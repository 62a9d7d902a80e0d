# A world of the three dogs suite (docs/results/generalisation.md): a free-standing pen in the field's centre, open at the top; the sheep start in the strip x 70-100.
# Otherwise the shipped three-dogs world; Strömbom keeps the schema's parameters (the one rule).
# changes: dogs.spawn.x, dogs.spawn.y, pen.entrance, pen.x, pen.y, sheep.spawn.x
extends: ../../three_dogs.yaml
name: suite_three_dogs_centre_open_up
pen:
  x: 37.5
  y: 37.5
  entrance: top
sheep:
  spawn:
    x:
    - 70.0
    - 100.0
    y:
    - 0.0
    - 100.0
