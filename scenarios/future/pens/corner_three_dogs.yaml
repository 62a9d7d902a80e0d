# A pen open on any side (issue 17), the reference point: the paper's pen, 25 x 25 in the
# field's top-left corner, open at the bottom, written out. Identical to
# scenarios/paper/three_dogs.yaml (the paper's world, bit for bit).
name: pen_corner_three_dogs
pen:
  x: 0.0
  y: 0.0
  size: 25.0
  entrance: bottom
dogs:
  count: 3
features: [position, other_dogs, nearest_free_sheep, centre_of_mass, steering_point]
gp:
  generations: 100
