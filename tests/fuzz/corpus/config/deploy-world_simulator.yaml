# deploy/config/world_simulator.yaml: every parameter of the world_simulator service, as
# `world_simulator --print-config` prints them (defaults: docs/services/world_simulator.md), for the
# Docker deployment (docker-compose.yml mounts deploy/config read-only at
# /situated/deploy/config and starts `world_simulator --config /situated/deploy/config/world_simulator.yaml`).
# Command-line flags (--PARAM VALUE, --domain, --namespace, --lockstep) override this file.
# Empty strings are written "" (a bare empty value is YAML null and is rejected).

workspace: paper-room  # workspace name (deploy/workspaces/) or path to a map_server .yaml or .txtpb
start: ""  # start pose 'x,y,theta' in m, m, rad (default: the workspace's, else picked from the seed)
start_clearance: 0.5  # m, clearance of a start pose picked from the seed
seed: 1  # seeds the sensor noise, wheel slip and a picked start pose
robot.radius: 0.18  # m, radius of the disc robot
robot.wheel_base: 0.3  # m, distance between the wheels
robot.max_wheel_speed: 0.6  # m/s, wheel speeds are saturated here
range_finder.beams: 24  # beams of the range finder (paper: 24)
range_finder.arc: 2.792526803190927  # rad, frontal arc of the range finder (paper: 160 deg)
range_finder.range_min: 0.2  # m, shortest measurable range (paper: 0.2)
range_finder.range_max: 5  # m, longest measurable range (paper: 5.0)
range_finder.period: 0.15  # s, one scan per period (paper: 0.15)
range_finder.noise_sigma: 0  # m, additive Gaussian range noise
range_finder.noise_proportional: 0  # fraction, range-proportional Gaussian noise
range_finder.dropout_probability: 0  # per beam, probability of an invalid (NaN) reading
slip_sigma: 0  # fraction, per-wheel Gaussian encoder error per period
substep: 0.01  # s, integration and collision-check step
max_sim_time: 0  # s, stop after this much simulated time (0: until stopped)
step_timeout: 5  # s, lock-step: warn when a command takes longer than this
resend_after: 0.5  # s, lock-step: send the scan again when no command came in this time
wait_truth_subscribers: 1  # lock-step: send the first scan only once this many /ground_truth readers listen
summary_file: ""  # write a JSON summary here at exit (steps, collisions, path)
