"""Agents the testbench can run beside GC-VLN: the reference upper bound and naive baselines."""
