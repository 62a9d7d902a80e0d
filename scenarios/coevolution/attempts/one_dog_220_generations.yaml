# The one-dog coevolution of the study's first round (docs/results/coevolution.md#the-first-rounds-one-dog-runs-220-generations-250-sheep-programs):
# the shipped one-dog coevolution (../one_dog.yaml) at the search's budget, 220 generations,
# with as many sheep programs as dogs (250). Kept to reproduce those runs, whose flocks the
# shipped runs' dogs are also measured against; a run costs 4.7 times a shipped one-dog run.
# changes: coevolution.sheep_population, gp.generations
extends: ../one_dog.yaml
name: coevolution_one_dog_220_generations
coevolution:
  sheep_population: 250
gp:
  generations: 220
