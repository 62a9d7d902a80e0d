# A gate (issue 36): the field is cut in two by a fence at x = 50 with a gap of 20 in it,
# between y = 45 and y = 65. The sheep start beyond it (x in [55, 100]) and the pen is the
# paper's, in the top-left corner, so the flock must be driven through the gate. Each dog also
# reads the path's next waypoint round the fences and the nearest fence (features path and
# fence, docs/world.md#paths). Three dogs; otherwise the shipped three-dog search (scenarios/three_dogs.yaml).
# changes: features, fences, sheep.spawn.x
extends: ../three_dogs.yaml
name: gate_three_dogs
fences:
  - {from: [50.0, 0.0], to: [50.0, 45.0]}
  - {from: [50.0, 65.0], to: [50.0, 100.0]}
sheep:
  spawn:
    x: [55.0, 100.0]
    y: [0.0, 100.0]
features: [position, other_dogs, nearest_free_sheep, centre_of_mass, steering_point, path, fence, rank]
