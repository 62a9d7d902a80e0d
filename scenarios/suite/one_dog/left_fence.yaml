# A world of the one dog suite (docs/results/generalisation.md): the pen against the middle of the left fence, open to the right.
# Otherwise the shipped one-dog world; Strömbom keeps the schema's parameters (the one rule).
# changes: dogs.spawn.y, pen.entrance, pen.y
extends: ../../one_dog.yaml
name: suite_one_dog_left_fence
pen:
  x: 0.0
  y: 37.5
  entrance: right
