# The shipped one-dog search (../one_dog.yaml, with its racing and restarts) kept small enough
# to read: a size limit of 30 nodes (gp.max_size), so that no program of the run, its best
# included, is larger; initial trees of depth 3, which mostly fit; and the run's readable dog,
# readable.txt: the smallest program within one standard error of the best on the validation
# episodes, among the best's candidates, the run's size archive and their pruned forms
# (docs/world.md#search-options). Chosen on tuning seeds 8 and 9 and confirmed on seeds 0-7 as
# scenarios/search/readable_one_dog_race_restarts.yaml, the same settings
# (docs/results/search.md#the-size-limit-with-racing-and-restarts-tuning-seeds-8-9).
# changes: gp.max_size, gp.ramp_depth, gp.readable
extends: ../one_dog.yaml
name: readable_one_dog
gp:
  max_size: 30
  ramp_depth: 3
  readable: true
