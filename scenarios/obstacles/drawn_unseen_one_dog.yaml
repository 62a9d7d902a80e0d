# The drawn layouts of drawn_one_dog.yaml, but layouts 10,000 to 10,099: drawn by the same
# rule from other streams, so that no dog evolved in drawn_one_dog.yaml met any of them
# (docs/world.md#drawn-layouts). For measuring, not for evolving.
# changes: drawn_obstacles.first_layout
extends: drawn_one_dog.yaml
name: drawn_unseen_one_dog
drawn_obstacles:
  first_layout: 10000
