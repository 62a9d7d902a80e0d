# The paper's one-dog experiment (scenarios/paper/one_dog.yaml) with the search that works
# better (docs/results/search.md). From search/one_dog_race_restarts.yaml: the dog also sees
# the flock's centre of mass and the steering point, and sees every point relative to itself
# (so "go to the steering point" is pair(steer_x, steer_y)); every individual of a generation
# meets the same episodes (identical programs run once); tournaments of 7; racing (each
# generation's 10 fittest are measured on 40 more episodes) and restarts (after 40 stalled
# generations). Added here: a size limit of 30 nodes (gp.max_size), so that every program of
# the run, its best included, is small enough to read, with initial trees of depth 3.
# changes: gp.max_size, gp.ramp_depth
extends: search/one_dog_race_restarts.yaml
name: one_dog
gp:
  max_size: 30
  ramp_depth: 3
