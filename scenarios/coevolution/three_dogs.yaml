# Coevolution, three dogs (docs/world.md#coevolution): the pen drawn per episode from the five
# placements of ../future/placements/placements_three_dogs.yaml, with a population of sheep
# programs (docs/world.md#sheep-program) beside the dogs', each side measured against the
# other's champion and a hall-of-fame member on the generation's shared starts.
# Issue 18's decision, as in one_dog.yaml: the sheep do not sense the pen (senses left out:
# their own position, the nearest dog and the flock's centre), the pen is drawn per episode,
# and the sheep's added force is capped at 0.01.
# The section is new as a whole, so each of its keys counts as changed:
# changes: coevolution.mode, coevolution.dog, coevolution.sheep_opponents, coevolution.dog_opponents, coevolution.hall_of_fame, coevolution.sheep_population, coevolution.ciao_every, coevolution.ciao_episodes, coevolution.sheep_genome, coevolution.forces_spread, coevolution.paper_sheep, coevolution.sheep_immigrants, sheep_program.max_force
extends: ../future/placements/placements_three_dogs.yaml
name: coevolution_three_dogs
coevolution: {}
sheep_program:
  max_force: 0.01
