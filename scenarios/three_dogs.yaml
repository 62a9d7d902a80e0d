# The paper's three-dog experiment (scenarios/paper/three_dogs.yaml) with the search that
# works better (docs/results/search.md). From search/three_dogs_stop.yaml: every dog also
# sees its rank among the dogs, so the one program they share can give them different roles,
# and sees every point relative to itself; every individual of a generation meets the same
# episodes (identical programs run once); tournaments of 7; the four functions of the authors'
# final runs; a size limit of 100 nodes (gp.max_size), with initial trees of depth 3; up to 200
# generations instead of the paper's 100, stopping early once each generation's best, measured
# on the same 200 validation starts, has not risen by more than 0.01 for 30 generations
# (docs/results/search.md#three-dogs-early-stopping).
extends: search/three_dogs_stop.yaml
name: three_dogs
