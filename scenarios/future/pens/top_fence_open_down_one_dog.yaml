# A pen open on any side (issue 17): the pen against the middle of the top fence, open at the
# bottom, its left and right sides fenced. The sheep's default region is then the field's
# bottom half (docs/world.md#spawn). Otherwise scenarios/one_dog.yaml (the shipped search).
# changes: dogs.spawn.x, pen.x, sheep.spawn.x, sheep.spawn.y
extends: ../../one_dog.yaml
name: pen_top_fence_open_down_one_dog
pen:
  x: 37.5
  y: 0.0
