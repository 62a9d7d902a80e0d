# Coevolution, one dog (docs/world.md#coevolution): the pen drawn per episode from the five
# placements of ../future/placements/placements_one_dog.yaml, with a population of sheep
# programs (docs/world.md#sheep-program) beside the dogs'. Every dog meets the previous
# generation's champion sheep program and one from the sheep's hall of fame, and every sheep
# program the champion dog and one from the dogs' hall of fame, in turn on the generation's
# shared starts (5 each); a dog scores the captured fraction, a sheep program one minus it.
# Issue 18's decision, for a game both sides can play:
# - the sheep do not sense the pen: sheep_program.senses is left out, so under coevolution it
#   is the sheep's own position, the nearest dog and the flock's centre (no entrance);
# - the pen is drawn per episode, so no fixed direction of escape pays;
# - the sheep's added force is capped at 0.01 (sheep_program.max_force), a fiftieth of the
#   default: at the default cap evolved sheep escape every dog from the first generation.
# For the cost (docs/results/coevolution.md#targets): 100 generations, not the search's 220 (the
# one-dog arms race levels off within its first tens), and 100 sheep programs beside the 250
# dogs, so that a generation runs 0.7 of the episodes.
# The section is new as a whole, so each of its keys counts as changed:
# changes: coevolution.mode, coevolution.dog, coevolution.sheep_opponents, coevolution.dog_opponents, coevolution.hall_of_fame, coevolution.sheep_population, coevolution.ciao_every, coevolution.ciao_episodes, coevolution.sheep_genome, coevolution.forces_spread, coevolution.paper_sheep, coevolution.sheep_immigrants, gp.generations, sheep_program.max_force
extends: ../future/placements/placements_one_dog.yaml
name: coevolution_one_dog
coevolution:
  sheep_population: 100
gp:
  generations: 100
sheep_program:
  max_force: 0.01
