"""Recording a run and reading it back: run.mcap, the live view, replay.

Modules: topics (what a run.mcap holds: names, frames, JSON schemas), messages (the snapshots
handed to the recorder), foxglove_geometry (REP-103 pieces of Foxglove messages), agent_views
(what an agent shows of itself, converted), recorder (`Recorder`: one run.mcap on simulated
time), live (the same channels over the Foxglove WebSocket protocol), replay (a run.mcap read
back, its metrics recomputed, its picture drawn).
"""
