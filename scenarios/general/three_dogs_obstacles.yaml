# The three-dog generalist started from Strömbom (three_dogs_seeded.yaml), evolved among drawn
# obstacles as well (issue 37's last draw, docs/results/generalisation.md#among-drawn-obstacles-a-pilot-that-lost):
# each of its ten pens has 20 layouts of up to two rectangles, 5 to 15 on a side and turned
# at any angle, each clear of that pen, its apron and its spawn regions
# (drawn_obstacles, docs/world.md#drawn-layouts). The strombom group it reads already follows
# the path round them (docs/world.md#strombom-feature). None of its layouts is a suite world.
# changes: drawn_obstacles.angle, drawn_obstacles.count, drawn_obstacles.first_layout, drawn_obstacles.gap, drawn_obstacles.layouts, drawn_obstacles.opening, drawn_obstacles.size, drawn_obstacles.walls
extends: three_dogs_seeded.yaml
name: general_three_dogs_obstacles
drawn_obstacles:
  layouts: 20
  count: [0, 2]
  size: [5.0, 15.0]
  angle: [0.0, 90.0]
