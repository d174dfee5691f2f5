"""One simulated episode: its context (ground truth, frames), agent, base, steps and the run.

Modules: context (what an episode knows before it starts), agent_setup (the scenario's agent),
base_link (the HAL driver it drives through), steps (the simulation as the control loop's
steps), failure_inputs (what the failure classifier reads), run (`run_episode`, its result).

The names of `run` are also this package's (`from testbench.runner.episode import
run_episode`), imported when first used.
"""

from testbench.runner.moved_modules import names_of

__getattr__ = names_of("testbench.runner.episode.run")
