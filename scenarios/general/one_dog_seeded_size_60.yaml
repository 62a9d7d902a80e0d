# The one-dog generalist started from Strömbom (one_dog_seeded.yaml) with room to grow
# (docs/results/generalisation.md#a-search-that-can-leave-its-start): a size limit of 60
# nodes instead of 30 (gp.max_size, docs/world.md#search-options), so that a program can
# keep Strömbom's steering and still condition it on what the dog sees (the vision group,
# the flock's size through it) and remembers.
# changes: gp.max_size
extends: one_dog_seeded.yaml
name: general_one_dog_seeded_size_60
gp:
  max_size: 60
