# A search candidate for one dog, shipped as scenarios/one_dog.yaml until issue 19 added racing
# and restarts to it, and the search the scenarios that extend this file were measured with: shared episodes,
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
