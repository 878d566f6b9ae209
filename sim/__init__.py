"""The PyBullet digital twin and what runs in it, in four folders:

- ``twin/``: the twin itself (``twin.twin.Twin`` for the reset/step contract);
- ``missions/``: collection missions in the twin, with faults, report, bag and plot;
- ``suites/``: scenario suites of docking accuracy (config, runner, report);
- ``dataset/``: the training dataset (render, labels, check, show, pack).
"""
