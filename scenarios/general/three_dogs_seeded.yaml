# The three-dog generalist started from Strömbom (docs/results/generalisation.md#started-from-strömbom):
# the three-dog generalist (three_dogs.yaml) whose dogs also read where Strömbom's
# collect-and-drive would send each of them (the strombom group, docs/world.md#strombom-feature),
# and whose first population holds one dog that does just that: it steers at that target with
# a gain of 0.05 (gp.initial_programs, docs/world.md#search-options). Evolution then refines
# the heuristic instead of rediscovering it; every other first program is drawn as before.
# changes: features, gp.initial_programs
extends: three_dogs.yaml
name: general_three_dogs_seeded
features: [position, other_dogs, nearest_free_sheep, centre_of_mass, steering_point, strombom, rank, vision, memory]
gp:
  initial_programs:
    - pair(mul(sub(stb_x, dog_x), 0.05), mul(sub(stb_y, dog_y), 0.05))
