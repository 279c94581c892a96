# Planner settings (ROS 2 params file). Field names = nl2ltl_ros.planning.PlannerConfig.
# start: omit for the world's default start, or give [x, y, z] / a full 12D state
# (ROS 2 params files cannot hold an empty list).
/**:  # every planner_node, in any namespace (ROS 2 params-file wildcard)
  ros__parameters:
    world: drone
    horizon: 40
    dt: 0.5
    solver: highs
    time_limit: 10.0
    # start: [6.0, 4.0, 1.0]
    max_velocity: 2.0
    max_acceleration: 3.0
    max_attitude: 0.5
    max_attitude_rate: 2.0
    max_attitude_accel: 6.0
    margin: 0.02
    max_improving_solutions: 0
    polish: true
    loop: auto
    mip_gap: 0.2
    threads: 1
    dense_samples: 10
    segment_constraints: true
    continuous_semantics: true
    coarse_factor: 4          # coarse-to-fine: schedule from a T/4-step plan (0: off)
    coarse_time_share: 0.2    # at most (coarse_max_nodes ends it first on most tasks); once more until 0.6 of the limit when it found none
    refine_time_share: 0.2    # at most, the fine MILPs near the coarse plan's schedule (+ what the coarse plan left): then the best plan
    coarser_first: true       # no obstacles: first a T/8-step plan ending hovering, then T/4 when it finds none
    refine_window: 2          # local search: fine steps a binary may move from the best schedule per pass
    max_nodes: 0              # branch-and-bound node limit of the full MILP (0: none)
    coarse_max_nodes: 50      # effort of the coarse MILP: nodes, the same on any CPU (the share is the backstop)
    pass_max_nodes: 1         # effort of each fine pass: the root node and its heuristics
    refine_passes: 2          # local search: at most this many windowed passes after the snap
    snap_hold: 4              # snap: memberships held this many steps on either side stay fixed (only switch times move; 0: off)
    schedule_window: 2        # obstacle worlds: first a schedule from a search over the free cells and the automaton; MILP binaries within this many steps of it (0: off)
