# Adaptability study (the paper's Figure 4): sheep spawn in the field's lower half instead of its right half.
# The three-dog world of scenarios/three_dogs.yaml with one change; simple-dog is run on
# it with one dog (evolution.paper overrides dogs.count and features).
name: lower_half_spawn
dogs:
  count: 3
features: [position, other_dogs, nearest_free_sheep, centre_of_mass, steering_point]
sheep:
  spawn:
    x: [0.0, 100.0]
    y: [50.0, 100.0]
