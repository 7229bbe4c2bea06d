# deploy/config/chaotic_planner.yaml: every parameter of the chaotic_planner service, as
# `chaotic_planner --print-config` prints them (defaults: docs/services/chaotic_planner.md), for the
# Docker deployment (docker-compose.yml mounts deploy/config read-only at
# /situated/deploy/config and starts `chaotic_planner --config /situated/deploy/config/chaotic_planner.yaml`).
# Command-line flags (--PARAM VALUE, --domain, --namespace, --lockstep) override this file.
# Empty strings are written "" (a bare empty value is YAML null and is rejected).

search: csd  # csd (eqs. 7-8, the paper), sd (eq. 6), random, annealing, exhaustive
replan: false  # receding horizon: plan again at every situated event (the paper: plan once)
goal_tolerance: 0.15  # replan: per-unit |p - p_d| below which the goal is reached
monitor: true  # plan once, but plan again from an event whose input departs from the plan's prediction by more than surprise
surprise: 0.3  # monitor: per-unit |p - p-hat| above which an event surprises the plan
max_replans: 6  # monitor: new plans per goal after the first, at most
replan_done_at_plan_end: false  # replan: DONE where the latest plan's program ends (false: when p matches the goal)
max_alternatives: 8  # distinct programs reported beside the chosen one
cost.tau_max: 15  # steps of the cascade, the longest program (paper: 15)
cost.distance_unit: 3  # index of the travel distance p^l in p
cost.goal_distance_weight: 1  # weight of p^l in E_g (1: eq. (4) as written; 0: the goal recognised by what is seen there)
cost.goal_context_weight: 0.2  # weight of the squared distance of c_tau from c_d in E_g when the goal carries a context (beyond the paper; 0: p_d alone)
cost.eps: 1  # epsilon of eq. (4), weight of E_g (paper: 1.0)
cost.gamma: 0.05  # gamma of eq. (4), weight of E_c (paper: 0.05)
cost.mu: 20  # mu of eq. (4), weight of E_m (paper: 20.0)
cost.temperature: 0.05  # T of E_m, steepness of the binarisation (paper: 0.05)
cost.distance: squared  # E_c: squared (paper) or linear
cost.tau_rule: goal_distance  # tau minimises goal_distance (eps E_g + gamma E_c) or full (the paper, with mu E_m)
cost.motor_input: clip  # x into the network: clip to [0, 1], squash, or raw (the paper)
csd.iterations: 40000  # CSD iterations per plan (Fig. 10: 2500)
csd.m: 1  # inertia m of eq. (8) (paper: 1.0)
csd.d0: 0.1  # d0 of eq. (8) (paper: 0.1)
csd.d1: -0.11  # d1 of eq. (8) (paper: -0.11)
csd.d2: 3.8  # d2 of eq. (8) (paper: 3.8)
csd.omega: 0.015707963267948967  # rad per iteration, omega of eq. (8) (paper: 2 pi / 400)
csd.kappa: 0.001  # kappa of eq. (7) (paper: 0.001)
csd.seed: 1  # initial motor units of the first plan (plan k uses seed + k)
csd.past_tau: binarise  # units past tau: binarise, freeze, or none (the paper)
sd.iterations: 2500  # steepest-descent iterations per plan
sd.eta: 0.02  # eta of eq. (6)
sd.alpha: 0.9  # alpha (momentum) of eq. (6)
sd.seed: 1  # initial motor units of the first plan
random.iterations: 2500  # random search: programs drawn per plan
random.seed: 1  # random search: seed of the first plan
annealing.iterations: 2500  # simulated annealing: moves per plan
annealing.t_start: 0.1  # simulated annealing: first temperature (cost units)
annealing.t_end: 0.001  # simulated annealing: last temperature (cost units)
annealing.seed: 1  # simulated annealing: seed of the first plan
exhaustive.max_length: 15  # exhaustive search: longest program
