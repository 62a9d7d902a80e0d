# Scattered posts (issue 36): eight posts, each a diamond 6 across (sides at 45 degrees),
# between the flock's half of the field and the pen. The pen and the sheep's region are the
# paper's. Each dog also reads the path's next waypoint round the posts and the nearest fence
# (features path and fence, docs/world.md#paths). Three dogs; otherwise the shipped three-dog
# search (scenarios/three_dogs.yaml).
# changes: features, obstacles
extends: ../three_dogs.yaml
name: posts_three_dogs
obstacles:
  - points: [[40.0, 17.0], [43.0, 20.0], [40.0, 23.0], [37.0, 20.0]]
  - points: [[35.0, 42.0], [38.0, 45.0], [35.0, 48.0], [32.0, 45.0]]
  - points: [[45.0, 67.0], [48.0, 70.0], [45.0, 73.0], [42.0, 70.0]]
  - points: [[20.0, 57.0], [23.0, 60.0], [20.0, 63.0], [17.0, 60.0]]
  - points: [[60.0, 32.0], [63.0, 35.0], [60.0, 38.0], [57.0, 35.0]]
  - points: [[65.0, 57.0], [68.0, 60.0], [65.0, 63.0], [62.0, 60.0]]
  - points: [[80.0, 22.0], [83.0, 25.0], [80.0, 28.0], [77.0, 25.0]]
  - points: [[80.0, 77.0], [83.0, 80.0], [80.0, 83.0], [77.0, 80.0]]
features: [position, other_dogs, nearest_free_sheep, centre_of_mass, steering_point, path, fence, rank]
