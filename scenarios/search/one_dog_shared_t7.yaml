# A search candidate for one dog: every individual of a generation meets the same 10
# episodes (new each generation; identical programs evaluated once), tournaments of 7.
# changes: gp.shared_episodes, gp.tournament_size
extends: ../paper/one_dog.yaml
name: one_dog_shared_t7
gp:
  shared_episodes: true
  tournament_size: 7
