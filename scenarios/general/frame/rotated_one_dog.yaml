# The pen frame's check: paper_one_dog.yaml turned a quarter round the field's centre,
# (x, y) -> (100 - y, x): the pen in the top-right corner, open to the left; the sheep's
# default region is then the bottom half and the dogs start in the pen.
# changes: dogs.spawn.x, pen.entrance, pen.x, sheep.spawn.x, sheep.spawn.y
extends: paper_one_dog.yaml
name: frame_rotated_one_dog
pen:
  x: 75.0
  entrance: left
