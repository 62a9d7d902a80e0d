# Adaptability study (the paper's Figure 4): 5 sheep instead of 20.
# The three-dog world of scenarios/paper/three_dogs.yaml with one change; simple-dog is run on
# it with one dog (evolution.paper overrides dogs.count and features).
# changes: sheep.count
extends: ../paper/three_dogs.yaml
sheep:
  count: 5
