"""The two engines behind one call: run these programs on these episode seeds."""
