# The three-dog generalist among drawn obstacles with the way round them
# (three_dogs_obstacles_paths.yaml) whose layouts may also hold a wall across the field
# (docs/results/generalisation.md#among-drawn-walls): up to one a layout, from the field's fence
# to the opposite side, with an opening 15 to 25 wide, clear of the pen, its apron and its
# spawn regions like every drawn obstacle (drawn_obstacles.walls, docs/world.md#drawn-layouts).
# The gate of the suite is such a wall, but at x = 50 with its opening at y 45-65: no layout here is it.
# changes: drawn_obstacles.walls
extends: three_dogs_obstacles_paths.yaml
name: general_three_dogs_walls
drawn_obstacles:
  walls: [0, 1]
