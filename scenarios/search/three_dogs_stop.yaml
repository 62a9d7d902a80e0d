# A search candidate for three dogs (issue 19): three_dogs_generations_200.yaml (a size limit
# of 100 nodes, 200 generations) with early stopping: the run ends once each generation's best,
# measured on the same 200 validation starts, has not risen by more than 0.01 for 30
# generations (gp.stop_after, gp.stop_min_delta; docs/world.md#search-options). Chosen on
# tuning seeds 9-12; not shipped: it stopped seed 2 at 0.914
# (docs/results/search.md#three-dogs-early-stopping).
# changes: gp.stop_after, gp.stop_min_delta
extends: three_dogs_generations_200.yaml
name: three_dogs_stop
gp:
  stop_after: 30
  stop_min_delta: 0.01
