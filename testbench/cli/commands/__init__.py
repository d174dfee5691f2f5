"""Subcommands of `testbench`; each module here is one command (see testbench.cli)."""
