# Adaptability study (the paper's Figure 4): weaker clustering, d_s = 5 instead of 20.
# The three-dog world of scenarios/paper/three_dogs.yaml with one change; simple-dog is run on
# it with one dog (evolution.paper overrides dogs.count and features).
# changes: forces.d_s
extends: ../paper/three_dogs.yaml
forces:
  d_s: 5.0
