"""Scenario files of format testbench/v1: strict models and loading with FILE:LINE errors."""
