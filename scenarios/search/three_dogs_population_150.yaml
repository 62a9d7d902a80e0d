# A search candidate for three dogs (issue 19): the shipped three-dog search (../three_dogs.yaml:
# three_dogs_size_100.yaml, a size limit of 100 nodes, for 200 generations) with a population
# of 150 instead of 250, so that a generation costs about 0.6 times and the 200 generations
# about what the paper's 100 do (docs/results/search.md#three-dogs-cheaper-generations).
# Not shipped: it ended seed 2 at 0.923, at 1.06 times the paper's cost.
# changes: gp.generations, gp.population
extends: three_dogs_size_100.yaml
name: three_dogs_population_150
gp:
  generations: 200
  population: 150
