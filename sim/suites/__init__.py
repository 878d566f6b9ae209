"""Scenario suites of docking accuracy: their config and expansion (``scenarios.py``), the runner
over a process pool (``runner.py``) and the report (``report.py``)."""
