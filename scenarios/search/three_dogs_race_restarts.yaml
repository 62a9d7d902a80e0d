# A search candidate for three dogs (issue 19): the shipped three-dog search with the racing
# and restarts of the shipped ../one_dog.yaml, at the same settings (they were chosen on one
# dog; three dogs were not tuned separately).
# changes: gp.race, gp.restart_after
extends: ../three_dogs.yaml
name: three_dogs_race_restarts
gp:
  race: 10
  restart_after: 40
