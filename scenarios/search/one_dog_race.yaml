# A search candidate for one dog (issue 19): the shipped search of the time
# (one_dog_relative_features.yaml) with racing, so that
# selection stops chasing the luck of 10 episodes: each generation's 10 fittest programs are
# measured on 40 more episodes (gp.race_episodes, by default), their fitness the mean over all
# 50 (docs/world.md#search-options).
# changes: gp.race
extends: one_dog_relative_features.yaml
name: one_dog_race
gp:
  race: 10
