# The one-dog search shipped as scenarios/one_dog.yaml before the size limit (issue 19):
# one_dog_relative_features.yaml with racing (each generation's 10 fittest are measured on 40
# more episodes, so that selection stops chasing the luck of 10) and restarts (a population
# whose best has not risen for 40 generations starts again; the hall of fame keeps every
# start's best). Its sweeps: docs/sweeps/one_dog_race_restarts/ (seeds 0-7) and
# docs/sweeps/tuning/one_dog_race_restarts/ (tuning seeds 8-9).
# changes: gp.race, gp.restart_after
extends: one_dog_relative_features.yaml
name: one_dog_race_restarts
gp:
  race: 10
  restart_after: 40
