"""Episode runner, metrics, suite, recording and reports."""
