"""`testbench plan`: GC-VLN on a scenario's fully known map, and its plan.png."""

from testbench.plan.planner import PlanResult, SolveRecord, plan_scenario

__all__ = ["PlanResult", "SolveRecord", "plan_scenario"]
