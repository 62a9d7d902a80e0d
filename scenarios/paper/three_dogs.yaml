# The paper's multi-dog experiment, exactly (docs/world.md#genetic-program): 20 sheep, three
# dogs that see their own position, the other dogs, the nearest free sheep, the flock's
# centre of mass and the steering point; population 250, 100 generations, each individual
# on 10 episodes of its own, binary tournaments, the paper's six functions.
name: paper_three_dogs
dogs:
  count: 3
features: [position, other_dogs, nearest_free_sheep, centre_of_mass, steering_point]
gp:
  generations: 100
