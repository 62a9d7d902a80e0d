# The three-dog generalist among drawn obstacles (three_dogs_obstacles.yaml) whose dogs also
# read the way round them (docs/results/generalisation.md#among-drawn-obstacles-with-the-way-round-them):
# the path group, the next waypoint of the shortest path from the flock to the pen's entrance
# and the steering point with that waypoint as its anchor, and the fence group, the nearest
# point of any fence or obstacle (docs/world.md#dog-features), as the obstacle worlds' dogs read them.
# changes: features
extends: three_dogs_obstacles.yaml
name: general_three_dogs_obstacles_paths
features: [position, other_dogs, nearest_free_sheep, centre_of_mass, steering_point, path, fence, strombom, rank, vision, memory]
