# A pen drawn per episode (issue 17): each episode's first random draw chooses one of five
# pens (docs/world.md#placements): the paper's corner open at the bottom, the middle of the
# left fence open right, the middle of the top fence open down, the top-right corner open
# left, the bottom-right corner open up; the sheep start in the half of the field clear of
# the pen drawn, the dogs in it. The dogs also read the pen feature group (where the
# entrance is and which way is in). Otherwise the search its results were measured with:
# scenarios/search/three_dogs_relative_rank.yaml, shipped before the size limit (docs/results/search.md).
# changes: dogs.spawn, features, pen.placements, sheep.spawn
extends: ../../search/three_dogs_relative_rank.yaml
name: placements_three_dogs
pen:
  placements:
    - {x: 0.0, y: 0.0, entrance: bottom}
    - {x: 0.0, y: 37.5, entrance: right}
    - {x: 37.5, y: 0.0, entrance: bottom}
    - {x: 75.0, y: 0.0, entrance: left}
    - {x: 75.0, y: 75.0, entrance: top}
features: [position, other_dogs, nearest_free_sheep, centre_of_mass, steering_point, rank, pen]
