# The pen frame's check: paper_one_dog.yaml reflected in the field's diagonal, (x, y) -> (y, x):
# the pen in the same corner, open to the right; the sheep's default region is the bottom half.
# changes: pen.entrance, sheep.spawn.x, sheep.spawn.y
extends: paper_one_dog.yaml
name: frame_transposed_one_dog
pen:
  entrance: right
