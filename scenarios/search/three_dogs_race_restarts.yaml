# A search candidate for three dogs (issue 19): the three-dog search then shipped
# (three_dogs_relative_rank.yaml) with the racing and restarts
# of ../one_dog.yaml as it was then, at the same settings (they were chosen on one
# dog; three dogs were not tuned separately).
# changes: gp.race, gp.restart_after
extends: three_dogs_relative_rank.yaml
name: three_dogs_race_restarts
gp:
  race: 10
  restart_after: 40
