"""Many runs: the suite (scenarios x seeds), the sweep (x parameter values), their engines.

Modules: run (`run_suite`, summary.json/.md, JUnit), sweep (`run_sweep`), stats (intervals),
engines (by name), engine_local (worker processes), engine_ray (Ray tasks), folder_transfer (a
run's folder sent back from a remote worker).

The names of `run` are also this package's (`from testbench.runner.suite import run_suite`),
imported when first used.
"""

from testbench.runner.moved_modules import names_of

__getattr__ = names_of("testbench.runner.suite.run")
