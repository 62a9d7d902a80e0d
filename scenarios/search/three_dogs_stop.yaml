# A search candidate for three dogs (issue 19): the shipped three-dog search (../three_dogs.yaml:
# three_dogs_size_100.yaml, a size limit of 100 nodes, for 200 generations) with early
# stopping: the run ends once each generation's best, measured on the same 200 validation
# starts, has not risen by more than 0.01 for 30 generations (gp.stop_after, gp.stop_min_delta;
# docs/world.md#search-options). Chosen on tuning seeds 9-12; not shipped: it stopped seed 2 at
# 0.914 (docs/results/search.md#three-dogs-early-stopping).
# changes: gp.generations, gp.stop_after, gp.stop_min_delta
extends: three_dogs_size_100.yaml
name: three_dogs_stop
gp:
  generations: 200
  stop_after: 30
  stop_min_delta: 0.01
