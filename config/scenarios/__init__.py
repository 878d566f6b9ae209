"""Scenario suite files (`trolleybot scenarios run NAME`)."""
