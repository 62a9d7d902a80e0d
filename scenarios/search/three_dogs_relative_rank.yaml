# A search candidate for three dogs, shipped as scenarios/three_dogs.yaml until issue 19 added
# a size limit and 100 more generations to it, and the search the scenarios that extend this
# file were measured with: as three_dogs_rank (shared episodes, tournaments of 7, the four
# functions, the dog's rank as a feature), and every point seen relative to the dog.
# changes: gp.shared_episodes, gp.tournament_size, gp.functions, features, feature_frame
extends: ../paper/three_dogs.yaml
name: three_dogs_relative_rank
features: [position, other_dogs, nearest_free_sheep, centre_of_mass, steering_point, rank]
feature_frame: relative
gp:
  shared_episodes: true
  tournament_size: 7
  functions: [add, sub, mul, qif]
