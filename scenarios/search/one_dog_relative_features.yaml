# A search candidate for one dog (the shipped scenarios/one_dog.yaml): shared episodes,
# tournaments of 7, the centre of mass and steering point as features, all seen relative to
# the dog.
# changes: features, feature_frame, gp.shared_episodes, gp.tournament_size
extends: ../paper/one_dog.yaml
name: one_dog_relative_features
features: [position, nearest_free_sheep, centre_of_mass, steering_point]
feature_frame: relative
gp:
  shared_episodes: true
  tournament_size: 7
