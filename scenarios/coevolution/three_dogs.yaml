# Coevolution, three dogs (docs/world.md#coevolution): the improved three-dog search as it
# was measured here (scenarios/search/three_dogs_relative_rank.yaml, without the size limit)
# with a population of sheep programs beside the dogs' (docs/world.md#sheep-program), each
# side measured against the other's champion and a hall-of-fame member on the generation's
# shared starts.
# The section is new as a whole, so each of its keys counts as changed:
# changes: coevolution.mode, coevolution.dog, coevolution.sheep_opponents, coevolution.dog_opponents, coevolution.hall_of_fame, coevolution.ciao_every, coevolution.ciao_episodes
extends: ../search/three_dogs_relative_rank.yaml
name: coevolution_three_dogs
coevolution: {}
