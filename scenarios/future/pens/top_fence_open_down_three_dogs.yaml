# A pen open on any side (issue 17): the pen against the middle of the top fence, open at the
# bottom, its left and right sides fenced. The sheep's default region is then the field's
# bottom half (docs/world.md#spawn). Otherwise scenarios/three_dogs.yaml (the shipped search).
# changes: dogs.spawn.x, pen.x, sheep.spawn.x, sheep.spawn.y
extends: ../../three_dogs.yaml
name: pen_top_fence_open_down_three_dogs
pen:
  x: 37.5
  y: 0.0
