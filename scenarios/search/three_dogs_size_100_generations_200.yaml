# A search candidate for three dogs (issue 19): the shipped three-dog search (../three_dogs.yaml),
# whose seeds' curves still rise at its last generation, run twice as long (200 generations)
# under a size limit of 100 nodes (initial trees of depth 3), so that the longer run does not
# bloat; a limit of 50 (../readable/three_dogs.yaml) cost fitness on seeds 1 and 2.
# changes: gp.generations, gp.max_size, gp.ramp_depth
extends: ../three_dogs.yaml
name: three_dogs_size_100_generations_200
gp:
  generations: 200
  max_size: 100
  ramp_depth: 3
