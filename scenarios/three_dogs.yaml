# The paper's three-dog experiment (scenarios/paper/three_dogs.yaml) with the search that
# works better (docs/results/search.md; docs/sweeps/three_dogs/): every dog
# also sees its rank among the dogs, so the one program they share can give them different
# roles, and sees every point relative to itself; every individual of a generation meets
# the same episodes (identical programs run once); tournaments of 7; the four functions of
# the authors' final runs.
# changes: features, feature_frame, gp.shared_episodes, gp.tournament_size, gp.functions
extends: paper/three_dogs.yaml
name: three_dogs
features: [position, other_dogs, nearest_free_sheep, centre_of_mass, steering_point, rank]
feature_frame: relative
gp:
  shared_episodes: true
  tournament_size: 7
  functions: [add, sub, mul, qif]
