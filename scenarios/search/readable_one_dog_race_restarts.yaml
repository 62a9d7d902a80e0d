# A readable-dog candidate for one dog (issue 19): scenarios/readable/one_dog.yaml (a size
# limit of 30 nodes) with the racing and restarts of the shipped ../one_dog.yaml, so that the
# small programs are chosen on 50 episodes, not 10, and a stalled population starts again.
# changes: gp.race, gp.restart_after
extends: ../readable/one_dog.yaml
name: readable_one_dog_race_restarts
gp:
  race: 10
  restart_after: 40
