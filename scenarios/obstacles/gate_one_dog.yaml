# A gate (issue 36): the field is cut in two by a fence at x = 50 with a gap of 20 in it,
# between y = 45 and y = 65. The sheep start beyond it (x in [55, 100]) and the pen is the
# paper's, in the top-left corner, so the flock must be driven through the gate. The dog also
# reads the path's next waypoint round the fences and the nearest fence (features path and
# fence, docs/world.md#paths). Otherwise the shipped one-dog search (scenarios/one_dog.yaml).
# changes: features, fences, sheep.spawn.x
extends: ../one_dog.yaml
name: gate_one_dog
fences:
  - {from: [50.0, 0.0], to: [50.0, 45.0]}
  - {from: [50.0, 65.0], to: [50.0, 100.0]}
sheep:
  spawn:
    x: [55.0, 100.0]
    y: [0.0, 100.0]
features: [position, nearest_free_sheep, centre_of_mass, steering_point, path, fence]
