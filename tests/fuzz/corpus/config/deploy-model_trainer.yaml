# deploy/config/model_trainer.yaml: every parameter of the model_trainer service, as
# `model_trainer --print-config` prints them (defaults: docs/services/model_trainer.md), for the
# Docker deployment (docker-compose.yml mounts deploy/config read-only at
# /situated/deploy/config and starts `model_trainer --config /situated/deploy/config/model_trainer.yaml`).
# Command-line flags (--PARAM VALUE, --domain, --namespace, --lockstep) override this file.
# Empty strings are written "" (a bare empty value is YAML null and is rejected).
# Differs from the defaults as `situated up` starts the trainer (`situated up --print-services`:
# the improved recipe, docs/LEARNING.md; train_at empty: the scenario asks for each training on
# /train_request) and in state_dir: the situated-state volume of docker-compose.yml.

sizes.p: 5  # sensory units P (paper: 5)
sizes.c: 6  # context units C (paper: 4)
sizes.hidden: 20  # hidden units H (paper: 12)
train.mode: warmup_closed_loop  # closed_loop_free_c0 (the paper), warmup_closed_loop, teacher_forced
train.window: 15  # samples per sub-sequence (paper: 15)
train.warmup: 10  # warmup_closed_loop: open-loop steps before the closed loop
train.lookahead: 7  # warmup_closed_loop: closed-loop steps after the warmup
train.adam: true  # Adam instead of momentum (learning_rate is Adam's step then, ~0.01)
train.stride: 2  # samples between window starts (0: the window length, no overlap, the paper)
train.iterations: 20000  # BPTT iterations per run (paper: 20000)
train.learning_rate: 0.01  # gradient step
train.momentum: 0.9  # momentum of the gradient descent
train.clip_norm: 1  # global L2 norm the gradient is clipped to
train.init_scale: 0.1  # initial weights uniform in +-init_scale
train.weight_decay: 0.03  # L2 penalty per weight: weight_decay * theta added to each gradient (0: off, the paper)
train.input_noise: 0  # std of Gaussian noise on the actual p fed in, fresh every iteration (0: off, the paper)
train.seed: 1  # seed of the first run (run r uses seed + r)
target_mse: 0.01  # runs repeat from fresh weights while MSE per output unit exceeds this (paper: 0.01)
max_runs: 5  # runs at most per training (the best is kept)
train_at: ""  # comma-separated dataset sizes at which to train (paper: 49,102,193)
state_dir: /situated/state/model_trainer  # keep dataset.rec, model.ckpt and trials.jsonl here (empty: memory only)
