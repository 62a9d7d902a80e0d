# A corridor to the pen (issue 36): a fence runs on from the pen's right side, from (25, 25)
# down to (25, 60), then flares out at 45 degrees to (40, 75), so the pen's entrance lies at
# the end of a corridor 25 wide and 35 long between it and the field's left fence. The flock
# must be brought round the fence's end and up the corridor. Each dog also reads the path's
# next waypoint and the nearest fence (features path and fence, docs/world.md#paths).
# Three dogs; otherwise the shipped three-dog search (scenarios/three_dogs.yaml).
# changes: features, fences
extends: ../three_dogs.yaml
name: corridor_three_dogs
fences:
  - {from: [25.0, 25.0], to: [25.0, 60.0]}
  - {from: [25.0, 60.0], to: [40.0, 75.0]}
features: [position, other_dogs, nearest_free_sheep, centre_of_mass, steering_point, path, fence, rank]
