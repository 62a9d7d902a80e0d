# Coevolution, three dogs started from Strömbom (docs/results/coevolution.md#three-dogs-started-from-strömbom):
# the shipped three-dog coevolution (../three_dogs.yaml: sheep that do not sense the pen, a
# pen drawn per episode, a cap of 0.01) whose dogs also read where Strömbom's collect-and-drive
# would send each of them (the strombom group, docs/world.md#strombom-feature), and whose first
# population holds one dog that steers at that target with a gain of 0.05 (gp.initial_programs,
# docs/world.md#search-options; the features are relative to the dog here, feature_frame:
# relative, so the target's offset is stb itself). The dogs then start from the heuristic that three Strömbom dogs
# play against evolved sheep, and evolution refines it against sheep that adapt.
# changes: features, gp.initial_programs
extends: ../three_dogs.yaml
name: coevolution_three_dogs_seeded
features: [position, other_dogs, nearest_free_sheep, centre_of_mass, steering_point, rank, pen, strombom]
gp:
  initial_programs:
    - pair(mul(stb_x, 0.05), mul(stb_y, 0.05))
