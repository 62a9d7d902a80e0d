# A search candidate for three dogs (issue 19): the shipped three-dog search (../three_dogs.yaml:
# three_dogs_size_100.yaml, a size limit of 100 nodes, for 200 generations) with each
# generation's shared episodes cut from 10 to 5, so that a generation costs about half and the
# 200 generations about what the paper's 100 do (docs/results/search.md#three-dogs-cheaper-generations).
# Chosen on tuning seeds 10 and 12; not shipped: it ended seed 1 at 0.938.
# changes: episodes, gp.generations
extends: three_dogs_size_100.yaml
name: three_dogs_episodes_5
episodes: 5
gp:
  generations: 200
