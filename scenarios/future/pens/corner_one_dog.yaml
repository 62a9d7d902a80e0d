# A pen open on any side (issue 17), the reference point: the paper's pen, 25 x 25 in the
# field's top-left corner, open at the bottom, written out. Identical to
# scenarios/paper/one_dog.yaml (the paper's world, bit for bit).
name: pen_corner_one_dog
pen:
  x: 0.0
  y: 0.0
  size: 25.0
  entrance: bottom

