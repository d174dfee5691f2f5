"""What a run's outcome is: the VLN-CE metrics, result.json, the failure cause, expectations.

Modules: metrics (SR, NE, OSR, SPL, nDTW, SDTW on planar paths), result (`Result`, result.json),
failure (`classify_failure`: why a run failed), expectations (a scenario's `expect` checked,
the exit status). Pure functions of plain data: nothing here runs an episode.
"""
