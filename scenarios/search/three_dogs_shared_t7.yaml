# A search candidate for three dogs: the paper's three-dog experiment with shared episodes
# (identical programs evaluated once) and tournaments of 7.
# changes: gp.shared_episodes, gp.tournament_size
extends: ../paper/three_dogs.yaml
name: three_dogs_shared_t7
gp:
  shared_episodes: true
  tournament_size: 7
