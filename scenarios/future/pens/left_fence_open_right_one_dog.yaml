# A pen open on any side (issue 17): the pen against the middle of the left fence, open to
# the right, its top and bottom sides fenced. The sheep's default region is then the field's
# right half (docs/world.md#spawn). Otherwise scenarios/one_dog.yaml (the shipped search).
# changes: dogs.spawn.y, pen.entrance, pen.y
extends: ../../one_dog.yaml
name: pen_left_fence_open_right_one_dog
pen:
  x: 0.0
  y: 37.5
  entrance: right
