"""The scenario: its schema with the paper's parameters as defaults, loading with `extends:`,
the feature table and the programs' vocabulary.

Imports nothing else of the package.
"""

from .loading import changed_settings, dump_scenario, load_scenario
from .schema import Scenario, ScenarioError, parse_scenario

__all__ = ["Scenario", "ScenarioError", "changed_settings", "dump_scenario", "load_scenario", "parse_scenario"]
