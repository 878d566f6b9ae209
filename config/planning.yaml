# Planning: where the robot stops relative to a trolley, and how paths are searched.
staging_distance_m: 0.8      # robot front to trolley rear frame at the staging pose (on the trolley's axis)
dock_gap_m: 0.05             # robot front to trolley rear frame when docked (the grasp reaches across)
clearance_margin_m: 0.12     # kept from every obstacle by every footprint point: odometry drifts 0.1-0.2 m between map matches
state_spaces: [reeds_shepp, dubins]  # each request plans in each (se2 | reeds_shepp | dubins), in order, each in the time the ones before left, and keeps the cheapest path (bench plan measures them)
turning_radius_m: 0.25       # Reeds-Shepp curves; the robot can also turn in place
planner: rrt_connect         # rrt_connect | bit_star | prm_star (bench plan measures them; see README)
time_limit_s: 1.0            # planning time per request before PlannerTimedOut
simplify_time_s: 0.05        # path shortcutting of each solution (0.2 and 0.5 s gave the same paths)
solutions_per_space: 2       # paths per state space: RRT-Connect's tree differs each time, and so do its detours
turn_cost_m_per_rad: 0.55    # a path's cost is its length plus this per radian turned: 0.5 m/s against 0.9 rad/s on the approach
waypoint_spacing_m: 0.05     # spacing of the interpolated path handed to control
corral_slot_gap_m: 0.35      # between parked trolleys and from the rails: room for odometry drift on the blind, trolley-held entry (2 lanes x 2 rows here)
start_escape_m: 0.6           # a start inside the clearance margin (odometry drift, a nudge) is left straight back or forward, up to this far, before planning
max_reverse_m: 0.3           # the camera looks ahead: a reverse stretch longer than this is driven forward, turned in place at its ends (robot alone; a held trolley's footprint is not front-back symmetric)
