# Adaptability study (the paper's Figure 4): sheep spawn in the field's lower half instead of its
# right half.
# The three-dog world of scenarios/paper/three_dogs.yaml with one change; simple-dog is run on
# it with one dog (evolution.paper overrides dogs.count and features).
# changes: sheep.spawn.x, sheep.spawn.y
extends: ../paper/three_dogs.yaml
sheep:
  spawn:
    x: [0.0, 100.0]
    y: [50.0, 100.0]
