# A drawn layout (issue 36): each episode meets one of 100 layouts (layouts 0 to 99) of two to
# six rectangles, each 5 to 15 on a side and turned at any angle, placed at random at least 6
# from each other, the fences, the pen, its entrance's apron and the spawn regions
# (drawn_obstacles, docs/world.md#drawn-layouts). The sheep start in the field's right third
# (x in [65, 100]), so that the obstacles stand between the flock and the pen. The pen is the
# paper's. The dog also reads the path's next waypoint round the obstacles and the nearest fence
# (features path and fence, docs/world.md#paths). Otherwise the shipped one-dog search
# (scenarios/one_dog.yaml).
# Layouts no dog here was evolved with: drawn_unseen_one_dog.yaml.
# changes: drawn_obstacles.angle, drawn_obstacles.count, drawn_obstacles.first_layout, drawn_obstacles.gap, drawn_obstacles.layouts, drawn_obstacles.opening, drawn_obstacles.size, drawn_obstacles.walls, features, sheep.spawn.x
extends: ../one_dog.yaml
name: drawn_one_dog
drawn_obstacles:
  count: [2, 6]
  size: [5.0, 15.0]
  angle: [0.0, 90.0]
sheep:
  spawn:
    x: [65.0, 100.0]
    y: [0.0, 100.0]
features: [position, nearest_free_sheep, centre_of_mass, steering_point, path, fence]
