# A search candidate for one dog: shared episodes, tournaments of 7, and the nearest free
# sheep seen relative to the dog (nfs - dog), so that "behind the sheep" is a sign test.
# changes: gp.shared_episodes, gp.tournament_size, feature_frame
extends: ../paper/one_dog.yaml
name: one_dog_relative
feature_frame: relative
gp:
  shared_episodes: true
  tournament_size: 7
