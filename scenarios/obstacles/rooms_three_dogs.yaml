# Two rooms joined by a door (issue 36): a wall across the field at y = 50, with a door 15
# wide between x = 60 and x = 75. The pen is the paper's, in the top room's left corner; the
# sheep start in the bottom room (y in [55, 100]), so the flock must be driven through the
# door and along the top room. Each dog also reads the path's next waypoint and the nearest
# fence (features path and fence, docs/world.md#paths). Three dogs; otherwise the shipped three-dog
# search (scenarios/three_dogs.yaml).
# changes: features, fences, sheep.spawn.x, sheep.spawn.y
extends: ../three_dogs.yaml
name: rooms_three_dogs
fences:
  - {from: [0.0, 50.0], to: [60.0, 50.0]}
  - {from: [75.0, 50.0], to: [100.0, 50.0]}
sheep:
  spawn:
    x: [0.0, 100.0]
    y: [55.0, 100.0]
features: [position, other_dogs, nearest_free_sheep, centre_of_mass, steering_point, path, fence, rank]
