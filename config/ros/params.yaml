# trolleybot's ROS 2 parameters, one section per node, in the format of `--ros-args --params-file`.
# `trolleybot ros launch` passes this file to every node (or the one named by --params FILE);
# its --scene, --autostart and --model flags override these. Each value here is the node's own
# default: a test keeps the two equal. The settings behind them stay in config/*.yaml, named by
# the path parameters (executive, model).
twin_bridge:
  ros__parameters:
    scene: default                # config/scenes name or YAML path: the twin's world
    seed: 0                       # sensor noise, people's timing, trolley builds
    mode: lockstep                # lockstep: step when the command for the last odometry arrives; realtime: wall clock
    command_timeout_s: 0.5        # wall s without a command before stepping with zero velocity
    max_real_time_factor: 1.0     # lockstep never faster than this times real time (0: unbounded)
    autostart: true               # configure and activate at start
    realism: d435i                # how kind the twin is (config/realism.yaml): ideal | d435i
odometry:
  ros__parameters:
    use_gyro: true                # heading from the camera IMU's gyro (config/odometry.yaml); false: from the wheels
perception:
  ros__parameters:
    model: ""                     # ONNX model with its card beside it; "": the shipped models/umcp.onnx
    threads: 2                    # onnxruntime intra-op threads
    network_period_s: 0.2         # the network's period while the mission asks for "coarse" (image time)
    autostart: true
    cue_max_age_s: 0.3            # the mission's cue (where its target stands) nearest a frame, used within this many s of it
mission:
  ros__parameters:
    scene: default                # the map: hall, furniture, corral (its trolleys and people are not read)
    autostart: false              # one mission for every trolley without a CollectTrolleys goal
    executive: ""                 # an executive YAML; "": config/executive.yaml
    view_rate_hz: 2.0             # tracks, markers, plan and obstacle memory
planner:
  ros__parameters:
    scene: default
    footprint: robot              # robot | transport (the robot holding a trolley)
path_follower:
  ros__parameters:
    control_dt_s: 0.05            # the MPC's period, s
live_view:
  ros__parameters:
    host: 127.0.0.1               # where the Foxglove WebSocket server listens
    port: 8765                    # its port (0: any free one, logged); ros launch --live-port sets it
    topics: [""]                  # the topics to relay; [""]: every topic of the graph
    discovery_period_s: 1.0       # how often the graph is looked at for new topics, s
