# Sheep programs evolved against a fixed dog (docs/world.md#coevolution, mode: sheep): the
# shipped one-dog dog, the improved search's best of the reproduction
# (docs/reproduction/one_dog_improved_best.txt, evolved on scenarios/search/one_dog_relative_features.yaml,
# then the shipped search, whose world this keeps). Only the sheep evolve; each meets that one dog on the generation's
# shared starts and scores one minus the captured fraction. Run it from the repository's
# folder: the dog's path is relative to the current folder, as a command's --controller.
# The fixed dog was evolved for the corner pen and cannot follow a pen drawn per episode, so the
# pen stays the paper's; as issue 18 decided, the sheep do not sense it (senses left out: their
# own position, the nearest dog and the flock's centre) and their force is capped at 0.01.
# The section is new as a whole, so each of its keys counts as changed:
# changes: coevolution.mode, coevolution.dog, coevolution.sheep_opponents, coevolution.dog_opponents, coevolution.hall_of_fame, coevolution.sheep_population, coevolution.ciao_every, coevolution.ciao_episodes, coevolution.sheep_genome, coevolution.forces_spread, coevolution.paper_sheep, coevolution.sheep_immigrants, sheep_program.max_force
extends: ../search/one_dog_relative_features.yaml
name: sheep_vs_shipped_dog
coevolution:
  mode: sheep
  dog: docs/reproduction/one_dog_improved_best.txt
  dog_opponents: 1
sheep_program:
  max_force: 0.01
