# A search candidate for one dog: shared episodes and tournaments of 7, and the dog also sees
# the flock's centre of mass and the steering point (the paper's one dog sees only its own
# position and the nearest free sheep).
# changes: gp.shared_episodes, gp.tournament_size, features
extends: ../paper/one_dog.yaml
name: one_dog_features
features: [position, nearest_free_sheep, centre_of_mass, steering_point]
gp:
  shared_episodes: true
  tournament_size: 7
