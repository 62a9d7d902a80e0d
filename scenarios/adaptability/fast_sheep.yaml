# Adaptability study (the paper's Figure 4): faster sheep, v_s = 3 instead of 1.
# The three-dog world of scenarios/paper/three_dogs.yaml with one change; simple-dog is run on
# it with one dog (evolution.paper overrides dogs.count and features).
# changes: sheep.v_max
extends: ../paper/three_dogs.yaml
sheep:
  v_max: 3.0
