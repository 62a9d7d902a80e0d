# A readable-dog candidate for one dog (issue 19), scenarios/readable/one_dog.yaml until that
# took the shipped racing and restarts too: the one-dog search of one_dog_relative_features.yaml
# kept small enough to read by a size limit of 30 nodes (gp.max_size), so that no program of the
# run, its best included, is larger; initial trees of depth 3, which mostly fit; and the run's
# readable dog, readable.txt (docs/world.md#search-options). Measured on tuning seeds 8 and 9
# and seeds 0-2 (docs/results/search.md#readable-dogs-under-a-size-limit-tuning-seeds).
# changes: gp.max_size, gp.ramp_depth, gp.readable
extends: one_dog_relative_features.yaml
name: readable_one_dog_max_size
gp:
  max_size: 30
  ramp_depth: 3
  readable: true
