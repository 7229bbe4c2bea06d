# deploy/config/branch_detector.yaml: every parameter of the branch_detector service, as
# `branch_detector --print-config` prints them (defaults: docs/services/branch_detector.md), for the
# Docker deployment (docker-compose.yml mounts deploy/config read-only at
# /situated/deploy/config and starts `branch_detector --config /situated/deploy/config/branch_detector.yaml`).
# Command-line flags (--PARAM VALUE, --domain, --namespace, --lockstep) override this file.
# Empty strings are written "" (a bare empty value is YAML null and is rejected).
# Differs from the defaults as `situated up` starts the branch detector: under lock-step it holds
# the robot until two readers hear /branch_event (the Kohonen encoder and the scenario).

speed: 0.3  # m/s, forward speed (paper: 0.3)
k_p: 0.3  # m/s per rad, gain of eq. (1) V_dif = k_p * theta_f
wheel_base: 0.3  # m, turns V_dif into a yaw rate
max_yaw_rate: 1.5  # rad/s, limit of the commanded yaw rate
confirm_lag: 0.45  # s, Delta T: a new maximum must persist this long to be a branch
match_gate: 0.35  # rad, largest jump of a tracked maximum between scans
refractory_distance: 0.5  # m, travel after an event during which new maxima are absorbed
terminal_range: 0.5  # m, forward range below which the robot is at a dead end
terminal_half_angle: 0.3  # rad, half-width of the forward cone of the terminal test
turn_rate: 1.2  # rad/s, yaw rate of the 180 degree turn at a terminal point
turn_tolerance: 0.05  # rad, the turn ends this close to pi
prefer_rightmost: true  # with several new maxima at once take the right-most (false: left-most)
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
