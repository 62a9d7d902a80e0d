"""Writing files atomically: each output whole or untouched. Imports nothing of the package."""
