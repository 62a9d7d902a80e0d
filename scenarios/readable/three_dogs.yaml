# The three-dog search kept small enough to read: the search shipped before the size limit of
# 100 (../search/three_dogs_relative_rank.yaml, 100 generations) under a size limit of 50 nodes
# (gp.max_size), so that no program of the run, its best included, is larger; initial trees of
# depth 3, which mostly fit; and the run's readable dog, readable.txt: the smallest program
# within one standard error of the best on the validation episodes, among the best's
# candidates, the run's size archive and their pruned forms (docs/world.md#search-options).
# Measured on tuning seeds 8-9 and confirmed on seeds 0-3 as the candidate
# readable_three_dogs_max_size, the same settings (its sweeps carry that name;
# docs/results/search.md#readable-three-dogs-a-size-limit-of-50).
# changes: gp.max_size, gp.ramp_depth, gp.readable
extends: ../search/three_dogs_relative_rank.yaml
name: readable_three_dogs
gp:
  max_size: 50
  ramp_depth: 3
  readable: true
