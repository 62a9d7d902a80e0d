# Coevolution, one dog (docs/world.md#coevolution): the improved one-dog search as it was
# measured here (scenarios/search/one_dog_relative_features.yaml, without racing and restarts) with a population of sheep programs beside the dogs'
# (docs/world.md#sheep-program). Every dog meets the previous generation's champion sheep
# program and one from the sheep's hall of fame, and every sheep program the champion dog
# and one from the dogs' hall of fame, in turn on the generation's shared starts (5 each);
# a dog scores the captured fraction, a sheep program one minus it.
# The section is new as a whole, so each of its keys counts as changed:
# changes: coevolution.mode, coevolution.dog, coevolution.sheep_opponents, coevolution.dog_opponents, coevolution.hall_of_fame, coevolution.ciao_every, coevolution.ciao_episodes
extends: ../search/one_dog_relative_features.yaml
name: coevolution_one_dog
coevolution: {}
