# The paper's three-dog experiment (scenarios/paper/three_dogs.yaml) with the search that
# works better (docs/results/search.md): search/three_dogs_generations_200.yaml, where the
# changes are listed (rank and relative features, shared episodes, tournaments of 7, the four
# functions, a size limit of 100 nodes, 200 generations).
extends: search/three_dogs_generations_200.yaml
name: three_dogs
