# The one-dog generalist started from Strömbom (docs/results/generalisation.md#started-from-strömbom):
# the one-dog generalist (one_dog.yaml) whose dog also reads where Strömbom's collect-and-drive
# would send it (the strombom group, docs/world.md#strombom-feature), and whose first
# population holds one dog that does just that: it steers at that target with a gain of 0.05
# (gp.initial_programs, docs/world.md#search-options). Evolution then refines the heuristic
# instead of rediscovering it; every other first program is drawn as before.
# changes: features, gp.initial_programs
extends: one_dog.yaml
name: general_one_dog_seeded
features: [position, nearest_free_sheep, centre_of_mass, steering_point, strombom, vision, memory]
gp:
  initial_programs:
    - pair(mul(sub(stb_x, dog_x), 0.05), mul(sub(stb_y, dog_y), 0.05))
