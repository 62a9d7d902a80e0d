# A readable-dog candidate for three dogs (issue 19): the shipped three-dog search
# (scenarios/three_dogs.yaml) under a size limit of 50 nodes (gp.max_size), the issue's
# three-dog readable size, with initial trees of depth 3, as scenarios/readable/one_dog.yaml
# draws them, and the run's readable dog, readable.txt (docs/world.md#search-options).
# changes: gp.max_size, gp.ramp_depth, gp.readable
extends: ../three_dogs.yaml
name: readable_three_dogs_max_size
gp:
  max_size: 50
  ramp_depth: 3
  readable: true
