# A search candidate for one dog: shared episodes, tournaments of 7, five islands of 50 with
# ring migration of 5 every 10 generations, and constant mutation beside subtree mutation.
# changes: gp.shared_episodes, gp.tournament_size, gp.islands, gp.p_constant_mutation
extends: ../paper/one_dog.yaml
name: one_dog_islands
gp:
  shared_episodes: true
  tournament_size: 7
  islands: 5
  p_constant_mutation: 0.1
