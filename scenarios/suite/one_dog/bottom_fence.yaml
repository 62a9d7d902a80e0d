# A world of the one dog suite (docs/results/generalisation.md): the pen against the middle of the bottom fence, open upwards.
# Otherwise the shipped one-dog world; Strömbom keeps the schema's parameters (the one rule).
# changes: dogs.spawn.x, dogs.spawn.y, pen.entrance, pen.x, pen.y, sheep.spawn.x, sheep.spawn.y
extends: ../../one_dog.yaml
name: suite_one_dog_bottom_fence
pen:
  x: 37.5
  y: 75.0
  entrance: top
