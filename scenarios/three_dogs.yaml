# The paper's three-dog experiment (scenarios/paper/three_dogs.yaml) with the search that
# works better (docs/results/search.md). From search/three_dogs_size_100.yaml: every dog also
# sees its rank among the dogs, so the one program they share can give them different roles,
# and sees every point relative to itself; every individual of a generation meets the same
# episodes (identical programs run once); tournaments of 7; the four functions of the authors'
# final runs; a size limit of 100 nodes (gp.max_size), with initial trees of depth 3. Added
# here: 200 generations instead of the paper's 100, since the runs still gain late
# (docs/results/search.md#three-dogs-a-size-limit-of-100-and-200-generations).
# changes: gp.generations
extends: search/three_dogs_size_100.yaml
name: three_dogs
gp:
  generations: 200
