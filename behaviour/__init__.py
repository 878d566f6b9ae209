"""Behaviour: the mission state machine and its recovery rules."""
