# A search candidate for three dogs (issue 19): the three-dog search shipped before it
# (three_dogs_relative_rank.yaml) under a size limit of 100 nodes (gp.max_size), with initial
# trees of depth 3, at the paper's 100 generations; a limit of 50 (../readable/three_dogs.yaml)
# had cost fitness on seeds 1 and 2. ../three_dogs.yaml runs it for 200 generations.
# changes: gp.max_size, gp.ramp_depth
extends: three_dogs_relative_rank.yaml
name: three_dogs_size_100
gp:
  max_size: 100
  ramp_depth: 3
