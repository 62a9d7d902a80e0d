# A search candidate for one dog (issue 19): racing and restarts together (one_dog_race.yaml
# and one_dog_restarts.yaml): the restarts then follow a raced, less lucky, best.
# changes: gp.race, gp.restart_after
extends: ../one_dog.yaml
name: one_dog_race_restarts
gp:
  race: 10
  restart_after: 40
