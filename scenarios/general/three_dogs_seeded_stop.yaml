# The three-dog generalist started from Strömbom (three_dogs_seeded.yaml) with early stopping
# (docs/results/generalisation.md#early-stopping): the run ends once each generation's best,
# measured on the same 200 validation starts, has not risen by more than 0.01 for 30
# generations (gp.stop_after, gp.stop_min_delta; docs/world.md#search-options), the rule chosen
# for the shipped three-dog search on its tuning seeds (docs/results/search.md#three-dogs-early-stopping),
# taken as it is: the generalist's seeded runs reach their plateau within 20-50 generations.
# changes: gp.stop_after, gp.stop_min_delta
extends: three_dogs_seeded.yaml
name: general_three_dogs_seeded_stop
gp:
  stop_after: 30
  stop_min_delta: 0.01
