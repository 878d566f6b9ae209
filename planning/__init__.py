"""Planning: maps and footprints, OMPL planner, staging/dock/corral poses, Ruckig profiles."""
