# The paper's one-dog experiment (scenarios/paper/one_dog.yaml) with the search that works
# better (docs/results/search.md; docs/sweeps/one_dog/). From one_dog_relative_features.yaml:
# the dog also sees the flock's centre of mass and the steering point, and sees every point
# relative to itself (so "go to the steering point" is pair(steer_x, steer_y)); every individual
# of a generation meets the same episodes (identical programs run once); tournaments of 7.
# Added here (issue 19): racing, so that selection stops chasing the luck of 10 episodes (each
# generation's 10 fittest are measured on 40 more), and restarts (a population whose best has
# not risen for 40 generations starts again; the hall of fame keeps every start's best).
# changes: gp.race, gp.restart_after
extends: search/one_dog_relative_features.yaml
name: one_dog
gp:
  race: 10
  restart_after: 40
