"""GC-VLN: instructions as graph constraints for training-free vision-and-language navigation.

The method only: decomposition, graph constraints, solver, navigation tree, perception,
mapping and local planning. It never imports the simulator, the testbench or bus drivers.
"""

__version__ = "0.1.0"
