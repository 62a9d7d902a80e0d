# The pen frame's check (docs/world.md#pen-frame, docs/results/generalisation.md): the shipped
# one-dog world with every point a dog reads, and its force, in the pen's frame. Its rotation
# (rotated_one_dog.yaml) and its reflection (transposed_one_dog.yaml) must score the same.
# changes: feature_frame, features
extends: ../../one_dog.yaml
name: frame_paper_one_dog
feature_frame: pen
features: [position, nearest_free_sheep, centre_of_mass, steering_point, pen]
