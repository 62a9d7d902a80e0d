# Adaptability study (the paper's Figure 4): 5 sheep instead of 20.
# The three-dog world of scenarios/three_dogs.yaml with one change; simple-dog is run on
# it with one dog (evolution.paper overrides dogs.count and features).
name: five_sheep
dogs:
  count: 3
features: [position, other_dogs, nearest_free_sheep, centre_of_mass, steering_point]
sheep:
  count: 5
