# The paper's one-dog experiment (scenarios/paper/one_dog.yaml) with the search that works
# better (docs/results/search.md; docs/sweeps/one_dog/): the dog also sees the
# flock's centre of mass and the steering point, and sees every point relative to itself
# (so "go to the steering point" is pair(steer_x, steer_y)); every individual of a
# generation meets the same episodes (identical programs run once); tournaments of 7.
# changes: features, feature_frame, gp.shared_episodes, gp.tournament_size
extends: paper/one_dog.yaml
name: one_dog
features: [position, nearest_free_sheep, centre_of_mass, steering_point]
feature_frame: relative
gp:
  shared_episodes: true
  tournament_size: 7
