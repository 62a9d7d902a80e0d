"""The scenario: its schema with the paper's parameters as defaults, loading with `extends:`, and the feature table.

Imports nothing else of the package.
"""
