"""Detectors that stand in for the network in pipeline tests: they find what the test says."""

from __future__ import annotations


class Given:
    """A detector that finds what it is given."""

    def __init__(self, found: list) -> None:
        self.found = found

    def detect(self, image, stages=None):
        return list(self.found)


class Blind:
    """A detector that finds nothing: the network with the handle and wheels out of view."""

    def detect(self, image, stages=None):
        return []
