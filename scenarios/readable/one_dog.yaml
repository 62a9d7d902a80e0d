# The one-dog search of scenarios/search/one_dog_relative_features.yaml kept small enough to read: a size limit
# of 30 nodes (gp.max_size), so that no program of the run, its best included, is larger; initial
# trees of depth 3, which mostly fit; and the run's readable dog, readable.txt: the smallest
# program within one standard error of the best on the validation episodes, among the best's
# candidates, the run's size archive and their pruned forms (docs/world.md#search-options).
# Chosen on tuning seeds 8 and 9 (docs/results/search.md#readable-dogs-under-a-size-limit-tuning-seeds).
# changes: gp.max_size, gp.ramp_depth, gp.readable
extends: ../search/one_dog_relative_features.yaml
name: readable_one_dog
gp:
  max_size: 30
  ramp_depth: 3
  readable: true
