# The stack's parameters (copilot --config). Every key is checked: an unknown or
# mistyped key is an error naming this file and the line. Keys left out keep the
# defaults documented beside each field in the C++ structs (stack/*/…_params).
control_period_s: 0.01        # MOTOR_DEMAND at 100 Hz
planning_period_s: 0.1        # local planner at 10 Hz
commit_distance_m: 3.0        # keep the committed door this close to it when the jambs leave the view
presume_leaf: true            # a leaf seen swung out at a jamb runs on, unseen, as far as the door is wide
goal_tolerance_m: 0.05

tracker:
  min_hits: 8                 # detections before the door icon shows (a run of false ones on a cabinet gap is shorter)
  max_misses: 10

costmap:
  size_m: 8.0                 # rolling window centred on the chair
  resolution_m: 0.05
  margin_m: 0.03              # the footprint polygon is lethal this close to an obstacle
  occupied_log_odds: 3        # two hits make a cell occupied: one stray return does not stop the chair
  clear_under_footprint: true # cells under the chair are free (forgets a pedestrian who passed the near blind zone)

planner:
  v_min_mps: 0.1              # the paper's defaults
  v_max_mps: 0.4
  w_max_rps: 0.3
  v_samples: 20               # 20 x 21 = 420 trajectories per cycle
  w_samples: 21
  horizon_s: 2.0
  spot_turn_gain_rad: 0.05    # from standstill, turns on the spot that face the way on by this much more (0: forward arcs only)
  brake_fallback: true        # nothing admissible at speed: the window's turns, braking to v_min_mps (false: stop)

route:                        # detours round what stands on the way to the centreline (stack/planning/route_guide.h)
  enabled: true               # false: only the centreline terms steer (the chair stops where they leave it no trajectory)

velocity:
  acc_mps2: 0.6               # comfort limits on the body velocity
  acc_rps2: 1.2
  pid:
    kp: 0.5                   # low gains: feed-forward does the work, stable with 150 ms of bus delay
    ki: 0.5

shared_control:
  override_threshold: 0.2     # joystick fraction that takes control back during a traversal
  sensors_timeout_s: 0.3
  encoders_timeout_s: 0.1
