# The corridor (../corridor_three_dogs.yaml) with its three dogs started from Strömbom
# (docs/results/obstacles.md#started-from-strömbom): they also read where Strömbom's
# collect-and-drive, following the path round the corridor fence, would send each of them (the
# strombom group, docs/world.md#strombom-feature), and the first population holds one dog that
# steers at that target with a gain of 0.05 (gp.initial_programs, docs/world.md#search-options;
# the features are relative to the dog here, feature_frame: relative, so the target's offset is
# stb itself).
# changes: features, gp.initial_programs
extends: ../corridor_three_dogs.yaml
name: corridor_three_dogs_seeded
features: [position, other_dogs, nearest_free_sheep, centre_of_mass, steering_point, path, fence, strombom, rank]
gp:
  initial_programs:
    - pair(mul(stb_x, 0.05), mul(stb_y, 0.05))
