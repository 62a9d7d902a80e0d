# A search candidate for one dog: shared episodes and epsilon-lexicase selection over them.
# changes: gp.shared_episodes, gp.selection
extends: ../paper/one_dog.yaml
name: one_dog_lexicase
gp:
  shared_episodes: true
  selection: lexicase
