"""Scenario files of format testbench/v1: strict models and loading with FILE:LINE errors."""

from testbench.scenario.loader import ScenarioLoadError, load_scenario, parse_scenario
from testbench.scenario.models import FORMAT, Scenario

__all__ = ["FORMAT", "Scenario", "ScenarioLoadError", "load_scenario", "parse_scenario"]
