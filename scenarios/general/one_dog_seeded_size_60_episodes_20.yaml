# The one-dog generalist started from Strömbom with a size limit of 60 nodes
# (one_dog_seeded_size_60.yaml), each generation's shared episodes raised from 10 to 20
# (docs/results/generalisation.md#more-episodes-a-generation): over worlds this varied (ten
# pens, 10 to 50 sheep, sight from 15 to 150), ten episodes a generation meet few of them, so
# that a program can win a generation on the draws it happened to meet.
# changes: episodes
extends: one_dog_seeded_size_60.yaml
name: general_one_dog_seeded_size_60_episodes_20
episodes: 20
