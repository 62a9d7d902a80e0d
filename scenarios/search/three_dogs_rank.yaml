# A search candidate for three dogs: shared episodes, tournaments of 7, the four functions
# of the authors' final runs, and each dog's rank among the dogs as a feature, so that one
# shared program can give the dogs different roles.
# changes: gp.shared_episodes, gp.tournament_size, gp.functions, features
extends: ../paper/three_dogs.yaml
name: three_dogs_rank
features: [position, other_dogs, nearest_free_sheep, centre_of_mass, steering_point, rank]
gp:
  shared_episodes: true
  tournament_size: 7
  functions: [add, sub, mul, qif]
