# deploy/config/branch_detector.yaml: every parameter of the branch_detector service, as
# `branch_detector --print-config` prints them (defaults: docs/services/branch_detector.md), for the
# Docker deployment (docker-compose.yml mounts deploy/config read-only at
# /situated/deploy/config and starts `branch_detector --config /situated/deploy/config/branch_detector.yaml`).
# Command-line flags (--PARAM VALUE, --domain, --namespace, --lockstep) override this file.
# Empty strings are written "" (a bare empty value is YAML null and is rejected).
# Differs from the defaults as `situated up` starts the branch detector: under lock-step it holds
# the robot until two readers hear /branch_event (the Kohonen encoder and the scenario).

base_tracking: false  # the base tracks a set-point between scans (eq. (1) carried forward, stops and turns ended exactly); false: a twist held until the next scan
interpolate_events: false  # branch places between scans: births midway, Delta T as path at `speed`, refractory and p^l from there
speed: 0.3  # m/s, forward speed (paper: 0.3)
k_p: 0.3  # m/s per rad, gain of eq. (1) V_dif = k_p * theta_f
wheel_base: 0.3  # m, turns V_dif into a yaw rate
max_yaw_rate: 1.5  # rad/s, limit of the commanded yaw rate
confirm_lag: 0.45  # s, Delta T: a new maximum must persist this long to be a branch
match_gate: 0.35  # rad, largest jump of a tracked maximum between scans
refractory_distance: 0.5  # m, travel after an event during which new maxima are absorbed
terminal_refractory: 0.5  # m, travel after a terminal point during which new maxima are absorbed
turning_gate: 4  # rad, new maxima born while the focus is further off the heading are absorbed (>= pi: never)
focus_tie: 0  # rad, after a turn maxima this close to equally far off the heading are a tie, won by the preferred side
terminal_range: 0.5  # m, forward range below which the robot is at a dead end
terminal_half_angle: 0.3  # rad, half-width of the forward cone of the terminal test
turn_rate: 1.2  # rad/s, yaw rate of the 180 degree turn at a terminal point
turn_from_wall: false  # the 180 degree turn is taken from the end wall's normal (false: from the arrival heading)
wall_fit_half_angle: 0.45  # rad, beams of the end wall's line fit
max_wall_skew: 0.5  # rad, a fitted end wall more oblique than this is ignored (the turn is pi)
turn_tolerance: 0.05  # rad, the turn ends this close to pi
prefer_rightmost: true  # with several new maxima at once take the right-most (false: left-most)
side_tie: 0  # rad, where the new maximum and the focus are this close to equally far off the heading (a fork), x = 1 takes the left one and x = 0 the right (0: x = 1 transfers, the paper)
opening_gap: 0.3  # m, a new maximum is a branch only if its basin showed an occlusion edge this deep during its Delta T (or, running out of the arc, an occluding corner seen within opening_memory lies beyond it); the far corner of a room or bend is none (0: every new maximum, the paper)
opening_memory: 1  # m of travel over which occluding corners are remembered for a maximum whose basin runs out of the arc
safety_distance: 0.45  # m, beams closer than this push the robot away
k_repulse: 0.12  # rad/s per 1/m, gain of the potential-field push
robot_radius: 0.18  # m, robot radius for the clear-path test of a heading
path_margin: 0.08  # m, extra lateral clearance the path of a heading keeps
path_lookahead: 0.8  # m, length of the straight path tested for a heading
heading_step: 0.0175  # rad, resolution of the search for a clear heading
slow_distance: 0.7  # m, below this forward range the speed ramps down
min_speed_fraction: 0.3  # fraction of speed kept at the terminal range
branch_probability: 0.5  # p(x = 1) of the random wandering policy (paper: 0.5)
seed: 1  # seed of the random wandering policy
wait_event_subscribers: 2  # lock-step: wait for this many /branch_event readers before starting
odom_wait: 2  # s, lock-step: how long a profile waits for odometry of its time
plan_wait: 5  # s, while a goal is active the robot stops after each event this long at most for /plan (0: never)
plan_steps_terminals: true  # a terminal point takes (and ignores) the plan's next entry
terminal_overshoot: 0.02  # m, the base stops this far inside the terminal range
centring_range: 0  # m, walls on both sides nearer than this centre the robot (0: off; beyond the paper)
k_centre: 0.3  # rad per unit offset, heading lean toward the corridor's middle
contact_distance: 0.21  # m, a beam this short is a contact: back off and turn away
stall_scans: 4  # scans of measured speed (/odom twist) below stall_fraction of the command: back off
stall_fraction: 0.2  # fraction of the commanded speed below which a scan counts as stalled (0: off)
backoff_distance: 0.15  # m, backwards path of a recovery
backoff_speed: 0.1  # m/s, speed of that back-off
recovery_turn: 0.8  # rad, in-place turn away from the nearest obstacle after the back-off
