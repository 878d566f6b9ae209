# The mission executive: how each state of the collection mission is done (behaviour/executive.py).
# Read by the twin's mission loop, the scenario suites and the ROS 2 mission node alike.

# observe: look for trolleys
observe_still_s: 1.0            # stand and look before turning
coarse_network_period_s: 0.2    # network rate while scanning and approaching (refine and dock: every frame)
scan_rate_rad_s: 0.6            # turning in place while scanning for trolleys

# approach and transport: reference profiles (Ruckig) for the MPC to track
approach_limits: {v_max_m_s: 0.5, a_max_m_s2: 0.4, j_max_m_s3: 2.0, omega_max_rad_s: 0.9, alpha_max_rad_s2: 1.5, jerk_angular_rad_s3: 6.0, v_reverse_max_m_s: 0.25}
# with a trolley: gentle turns, or its casters drag the drive wheels sideways and odometry
# drifts (4-5 deg over a mission measured with 0.25 m turns at 0.6 rad/s)
transport_limits: {v_max_m_s: 0.35, a_max_m_s2: 0.25, j_max_m_s3: 1.5, omega_max_rad_s: 0.35, alpha_max_rad_s2: 0.6, jerk_angular_rad_s3: 3.0, v_reverse_max_m_s: 0.25}
transport_turning_radius_m: 0.7
back_off_limits: {v_max_m_s: 0.2, a_max_m_s2: 0.2, j_max_m_s3: 1.0, omega_max_rad_s: 0.5, alpha_max_rad_s2: 1.0, jerk_angular_rad_s3: 4.0, v_reverse_max_m_s: 0.25}
replan_shift_m: 0.4             # the target's staging pose moved this much: plan again (counted
                                # against max_replans only when the trolley's position moved this much)
replan_turn_deg: 25.0
replan_min_distance_m: 1.2      # closer than this the dock corrects instead
track_fresh_s: 1.0              # the target's track measured within this is news; an older one is not taken
# the camera this close to the target's estimate (its centre): the trolley runs out of the image
# and keypoint poses come 40-110 deg off in yaw; one taken sent the robot to the trolley's side
# while a restage's path passed near it (paper_grid, generated under d435i). The estimate stands
# until refine's fits correct it
keypoint_min_range_m: 2.5
# nor while the trolley's far edge (the estimate's bearing plus the trolley's angular half extent,
# its half diagonal over the range: 3 deg at 9 m, 10 deg at 2.7 m) stands this far off the camera's
# axis (half field of view 27.5 deg): 28-31 deg off, 3 m away, a keypoint yaw came 83 deg off twice
# in one run (paper_grid/dir060_d09.0_yaw000); a gate of 18 deg on the centre alone dropped every
# update from 9 m, 20 deg off, in paper_grid/dir015_d09.0_yaw090
keypoint_max_bearing_deg: 26.0
arrive_tolerance_m: 0.15        # end of a tracked path: close enough to the goal
arrive_extra_s: 4.0             # after the reference ends, time to catch up with it

# people and other things depth sees that the map lacks
block_lookahead_m: 1.0          # path ahead checked against depth obstacles
block_margin_m: 0.08            # around the footprint
obstacle_max_age_s: 0.35        # depth points older than this are not trusted
blocker_search_m: 1.5           # no path: the remembered point or tracked trolley nearest the staging pose within this is what to look at;
                                # a tracked trolley this near it is looked at once before the plan takes the other end
look_gain_per_s: 1.5            # turning to look: turn rate per rad of heading error (capped at scan_rate_rad_s)
look_aligned_deg: 10.0          # facing it within this: done turning
dock_margin_m: 0.05             # the straight drive from staging to dock pose keeps this clear of depth points
dock_way_wait_s: 8.0            # someone on that drive: stand and wait this long before planning again
dock_way_still_s: 3.0           # ... or this long when they stand still there: most likely waiting for the robot
                                # (walkers yield to it); a person crossing clears the way in 1-2 s, and the trail
                                # they leave in the obstacle memory (planning.yaml passing_s, 2 s) stands still too
dock_way_still_m: 0.15          # standing still: their nearest point on the way moves less than this (d435i noise
                                # at 1-2 m is ~1 cm; a walker at 0.5 m/s covers it in 0.3 s)
make_room_m: 1.0                # then back up this far (they may be waiting for the robot) before waiting;
                                # also the straight step away from a trolley estimate whose box takes in the robot
look_turn_s: 8.0                # no path: turn this long at most to face what blocks the goal
make_room_near_m: 1.5           # ... and when it is this near the robot, back away make_room_m from it then
                                # (a walker who stopped for the robot there waits while the robot waits)
wait_s: 2.0                     # in wait, before planning again
# robot front to trolley rear at the staging pose when planning.yaml's (0.8 m) is occupied,
# tried in this order: someone standing just behind it leaves room nearer or farther on the axis.
# 0.5 m: a person 0.6 m behind the staging pose, their remembered depth within the margin of the
# 0.65 m pose with a keypoint estimate 7 cm near (occlusion/standing_beside_line_yaw000, d435i);
# the camera is then 0.54 m from the panel, beyond dock_refresh_min_m, the fit region in view
staging_fallbacks_m: [0.65, 0.5, 1.0, 1.2]
# a staging pose from which refine got no rear-plane fit (the trolley hidden, or its front taken
# for its rear) is not planned again for that trolley: its other end first (unless the panel was
# seen), then the distances above. Keypoint estimates of one trolley from afar scatter by up to
# 0.6 m (measured in occlusion/standing_beside_line), so they count as one within this:
same_trolley_m: 1.0
# ... and estimates of its yaw within this look at it from one staging pose. Wider (90 deg, "the
# same end"), a first estimate 71 deg off left the rear blind in the record when the robot had
# looked from 1.6 m beside its staging pose; the plan went to the front, and the mission ran out
# of time (paper_grid/dir030_d03.0_yaw210, ideal and d435i)
same_view_deg: 30.0
viewpoint:                      # a full turn found no trolley while someone (or a pillar) hid the floor: look from aside
  cluster_link_m: 0.35          # points closer than this belong to one occluder
  min_points: 3                 # smaller clusters are noise
  max_width_m: 2.5              # wider clusters are walls or furniture the map lacks, not a person
  occluder_range_m: [0.8, 5.0]  # from the robot; beyond, the trolley would be out of range anyway
  hidden_depth_m: 2.5           # the region behind an occluder worth seeing, m past it
  trolley_room_m: 0.3           # a trolley fits where the map is this far away (half its width, about)
  side_steps_m: [1.5, 2.0, 1.0] # tried in this order, both sides
  sight_clearance_m: 0.35       # the new line of sight passes the occluder's edge by this
  pose_clearance_m: 0.6         # a viewpoint keeps this far from the map and from depth points
  visited_m: 1.0                # a viewpoint this close to one already used is not offered again
  seen_range_m: 8.0             # floor this close to an earlier full turn's spot, in its line of sight, counts as seen
max_viewpoints: 2               # looks from aside before "no trolley left" (per trolley found)

# refine at the staging pose, then dock
refine_samples: 5               # rear-plane fits averaged at the staging pose
# a full turn at the staging pose, its depth matched to the map, before the first dock of a
# trolley: the transport leg that follows is driven blind (the held trolley fills the image),
# so it should start from a map pose without the approach's odometry drift (1-2 deg measured)
scan_at_staging: true
refine_restage_s: 3.0           # no fit this long (since the last one): plan a new staging pose
refine_seen_s: 1.0              # no fit by then, but the target detected within this: stage again from its keypoint pose
# the refined trolley puts the robot this far off its staging pose: stage again, so the dock
# is a short straight drive (a dock that corrects 5 cm sideways swings a corner into the trolley)
restage_lateral_m: 0.04
restage_yaw_deg: 5.0
max_restages: 2                 # per trolley
# past max_restages the dock corrects what is left, but not from this far off the refined axis:
# from 52 cm and 43 deg the dock drove the chassis into the trolley's frame (generated under
# d435i); the robot stages again (bounded by the machine's max_replans) instead
dock_capture_lateral_m: 0.10
dock_capture_yaw_deg: 10.0
# arrived at the staging pose, the target's estimate (its last update from afar) puts the staging
# pose this far away: stage again before fitting. An update just short of replan_shift_m as the
# approach closed in left the robot 0.4 m nearer than planned, too near for the network to see
# the trolley whole (paper_grid under d435i)
arrival_restage_m: 0.15
refine_match_m: 0.5             # a fit belongs to the target within this distance
dock_refresh_min_m: 0.45        # camera to panel: closer, depth is too near to fit
dock_tolerance_m: 0.008         # odometry against the refined dock pose, to grasp
dock_tolerance_deg: 0.6
dock_settle_s: 0.5
dock_still_m_s: 0.01            # commanded and measured speed below this counts as standing
dock_still_rad_s: 0.02          # and a commanded turn rate below this
# The trolley stands still while the robot docks, so a turn of its fitted pose against the
# odometry path length is odometry heading drift (one wheel 2 % large: ~3 deg per metre). The dock
# target is each fit carried to the dock's end by that turn, then averaged.
dock_drift:
  window: 20                    # the last fits averaged into the target
  min_fits: 5
  min_span_m: 0.15              # odometry driven between the first and last fit before a slope counts
  turn_floor_deg_per_m: 2.0     # nominal odometry and fit noise read 0.7-1.8 deg/m on paper_grid docks
  turn_max_deg_per_m: 10.0      # a 6 % wheel mismatch; larger is not odometry

# grasp, transport, release
grasp_lateral_max_m: 0.012      # grasp bar off the gripper axis beyond this: do not try
grasp_settle_s: 1.0             # after closing, time for the switch to say holding
# The bar's estimate is off by the camera's unknown mounting error and the fits' error (d435i docks
# read -15..+10 mm), about the window the jaws allow (fingertips -15 mm short of the bar's axis to
# +12 mm past it, where the arm meets the bar); so the arm reaches fast to this short of the
# estimate, then slowly on until the beam across the jaws' tips breaks on the bar's near side.
grasp_search_m: 0.035
grasp_search_speed_m_s: 0.02    # 1 mm per control period: the beam's reading lags the arm by that
back_off_m: 0.75                # from the dock gap back to the staging distance
back_off_tolerance_m: 0.05      # backed off: this close to the back-off pose
back_off_extra_s: 2.0           # or this long after the reverse reference ended
corral_run_in_m: 0.5            # the straight finish into a slot starts this far outside the corral entry

# what the robot believes about the hall (planning/world_model.py): detections into tracks,
# depth points the map lacks, the map match, trolleys delivered and given up
world:
  min_score: 0.5                  # detections below this do not reach the tracker
  min_track_score: 0.7            # a trolley to collect: its detections scored this on average
  min_wall_clearance_m: 0.15      # a trolley centre closer to a wall or furniture is a false pose
  unseen_s: 1.5                   # a track in plain view and not detected this long is dropped
  unseen_range_m: [1.2, 6.0]      # "plain view": this range from the camera
  unseen_bearing_deg: 20.0        # and within this bearing (the image's half width is 27 deg)
  # at any range, one undetected that long is dropped when depth sees through its box: this many
  # rays cross it and end this far past it, and at most this share of that many end inside it
  # (a real trolley stops most rays aimed at it; a bad detection's track none)
  seen_through_min_rays: 50
  seen_through_beyond_m: 0.3
  seen_through_max_inside: 0.05
  # trolleys stand still, but far views are biased: the process noise lets closer views win
  tracker:
    position_noise_m_per_sqrt_s: 0.1
    yaw_noise_deg_per_sqrt_s: 5.0
    gate_chi2: 11.34              # 99 % for 3 degrees of freedom
    confirm_hits: 3
    max_age_s: 60.0
    merge_m: 0.45                 # two tracks this close are one trolley
    yaw_ambiguous_methods: [umcp, epnp]   # their yaw may be half a turn off
  trolley_inflate_m: [0.15, 0.45] # tracked trolleys grow by 2 sigma, within these bounds
  map_explained_m: 0.15           # depth points this close to map structure are the map
  body_depth_m: 0.25              # what depth sees of a person is their front; the rest is this deep behind it
  memory:
    cell_m: 0.10                  # a finer grid inflates less: 15 cm cells (0.12 m discs) closed a 0.3 m gap beside a person
    # a cell not seen again this long is forgotten: longer than a refine at the staging pose
    # (10-15 s facing the trolley) plus the approach that saw the people beside it
    memory_s: 45.0
    # a cell seen over this long is something standing; one seen for less is someone walking
    # through it (a 0.45 m wide person at 0.8 m/s covers a 10 cm cell for about 0.7 s) ...
    standing_s: 1.0
    passing_s: 2.0                # ... and is forgotten this soon
    view_half_angle_deg: 24.0     # within the image's 27.5 deg half width, less its edges
    view_range_m: [0.7, 3.6]      # where depth sees the floor (obstacles to 4 m)
    clear_before_m: 0.3           # a cell this much nearer than depth's nearest return on its bearing is free
    bearing_bin_deg: 1.5
  depth_cell_radius_m: 0.075     # a remembered memory cell is a disc this wide in the planning map (half the cell diagonal, 0.071 m, and a little)
  trolley_points_margin_m: 0.15   # depth points this far around a trolley's box are the trolley's (its pose is not exact)
  held_points_margin_m: 0.05      # and around the held trolley, whose place on the robot is known
  held_track_match_m: 0.8         # a track this close to the held trolley's spot is that trolley (its id may have changed)
  held_forget_m: 0.7              # grasped: remembered points this close to the trolley's centre leave with it (half its diagonal)
  max_give_ups: 2                 # a trolley given up this often is not taken again
  give_up_match_m: 0.6            # a trolley this close to one given up is that trolley
  scan_point_stride: 3            # keep every 3rd depth obstacle point of a scan frame
  scan_trolley_clear_m: 0.7       # scan points this close to a trolley are not map structure
  relocalise:                     # the scan matched to the map
    max_shift_m: 0.6
    max_turn_deg: 8.0
    truncate_m: 0.25              # a point farther than this from any obstacle costs this much
    min_points: 300
    max_points: 3000              # a scan is thinned to this many points
    min_inliers: 0.5              # accept only a correction that leaves this fraction on the map
    min_cost_drop: 0.15           # and lowers the mean truncated distance by this fraction
    min_correction_m: 0.05        # smaller corrections are within the map's grid: not applied
    min_correction_deg: 0.5
    prior_per_m: 0.02             # cost per metre of shift: a wall alone does not fix the position along it
    prior_per_rad: 0.05
  target_match_m: 1.0             # a track this close to the target's estimate is the target
  corral_margin_m: 0.3            # trolleys this close to the corral count as delivered
  # a track in the corral this close to a slot we filled is that trolley: keypoint poses from
  # the back-off pose, 1-2 m away with the wheels out of view, are 0.2-0.4 m off (bench localise)
  corral_track_match_m: 0.8

# recovery: retries per trolley and leg, and the longest each state may last (s of sim time)
machine:
  max_dock_retries: 2
  max_searches: 3               # per trolley, before it is given up
  max_replans: 5                # per leg (approach or transport): the target's moves, and apart from them the waits for a blocked path
  max_dock_way_waits: 5         # per trolley: someone standing on the way from staging to dock pose, made room for
  timeouts_s: {observe: 30.0, plan: 5.0, approach: 120.0, refine: 35.0, dock: 40.0, grasp: 20.0, transport: 180.0, release: 20.0, back_off: 20.0, search: 45.0, wait: 30.0}
