"""trolleybot: an autonomy stack for robots that collect luggage trolleys at airports.

Areas import as ``trolleybot.<area>``: perception, planning, control, behaviour, sim.
"""

__version__ = "0.1.0"
