# A search candidate for three dogs (issue 19): three_dogs_episodes_5.yaml (the shipped
# three-dog search with 5 shared episodes a generation instead of 10, about the paper's cost)
# with ties in captured fraction broken by pen time (gp.tie_break), so that tournaments, elites
# and the hall of fame still tell dogs apart once they pen every sheep of the episodes (with 5
# episodes the best did from generation 13-27 on); dogs that pen sooner also end episodes sooner
# (docs/results/search.md#three-dogs-a-tie-break-racing-and-screening).
# changes: gp.tie_break
extends: three_dogs_episodes_5.yaml
name: three_dogs_pen_time_episodes_5
gp:
  tie_break: pen_time
