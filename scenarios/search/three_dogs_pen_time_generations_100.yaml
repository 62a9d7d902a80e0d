# A search candidate for three dogs (issue 19): three_dogs_size_100.yaml (the shipped three-dog
# search at the paper's 100 generations instead of 200, about the paper's cost) with ties in
# captured fraction broken by pen time (gp.tie_break), so that tournaments, elites and the hall
# of fame still tell dogs apart once they pen every sheep of the episodes; dogs that pen sooner
# also end episodes sooner (docs/results/search.md#three-dogs-a-tie-break-racing-and-screening).
# changes: gp.tie_break
extends: three_dogs_size_100.yaml
name: three_dogs_pen_time_generations_100
gp:
  tie_break: pen_time
