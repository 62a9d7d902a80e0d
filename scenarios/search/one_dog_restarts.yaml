# A search candidate for one dog (issue 19): the shipped search of the time
# (one_dog_relative_features.yaml) with restarts: a population
# whose best training fitness has not risen for 40 generations starts again from a new
# initial population; the hall of fame keeps every start's best (docs/world.md#search-options).
# changes: gp.restart_after
extends: one_dog_relative_features.yaml
name: one_dog_restarts
gp:
  restart_after: 40
