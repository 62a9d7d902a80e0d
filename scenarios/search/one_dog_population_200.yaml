# A search candidate for one dog (issue 19): one_dog_race_restarts.yaml (then the shipped
# one_dog.yaml) with a population of 200 instead of 250, so that a run costs no more than the
# paper's. Racing measures each generation's 10 fittest on 40 more episodes, 400 a generation on
# top of the population's; with 200 programs a generation runs about 2,000 + 400 episodes,
# against the paper's 2,500.
# Measured: 0.90 times the paper's cost, but 0.826 on seed 4 (docs/results/search.md).
# changes: gp.population
extends: one_dog_race_restarts.yaml
name: one_dog_population_200
gp:
  population: 200
