# A world of the one dog suite (docs/results/generalisation.md): the pen against the middle of the right fence, open to the left; dogs that see 25.
# Otherwise the shipped one-dog world; Strömbom keeps the schema's parameters (the one rule).
# changes: dogs.spawn.x, dogs.spawn.y, dogs.vision, pen.entrance, pen.x, pen.y, sheep.spawn.x
extends: ../../one_dog.yaml
name: suite_one_dog_right_fence_vision_25
pen:
  x: 75.0
  y: 37.5
  entrance: left
dogs:
  vision: 25.0
