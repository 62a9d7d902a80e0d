# A search candidate for three dogs (issue 19): the shipped three-dog search (../three_dogs.yaml)
# under a size limit of 100 nodes, with initial trees of depth 3, at the paper's 100
# generations; a limit of 50 (../readable/three_dogs.yaml) cost fitness on seeds 1 and 2.
# changes: gp.max_size, gp.ramp_depth
extends: ../three_dogs.yaml
name: three_dogs_size_100
gp:
  max_size: 100
  ramp_depth: 3
