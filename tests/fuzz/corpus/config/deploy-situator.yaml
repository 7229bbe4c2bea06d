# deploy/config/situator.yaml: every parameter of the situator service, as
# `situator --print-config` prints them (defaults: docs/services/situator.md), for the
# Docker deployment (docker-compose.yml mounts deploy/config read-only at
# /situated/deploy/config and starts `situator --config /situated/deploy/config/situator.yaml`).
# Command-line flags (--PARAM VALUE, --domain, --namespace, --lockstep) override this file.
# Empty strings are written "" (a bare empty value is YAML null and is rejected).

threshold: 0.15  # per-unit |p - p-hat| below which a prediction is good (paper: 0.15)
successes: 2  # good predictions in succession to be situated (paper: 2)
hypotheses: 1  # contexts followed at once while not situated: the carried one and fresh random draws; the first to predict `successes` times in a row is the situation (1: the paper's single context)
context_lo: 0  # the random initial context is uniform in [lo, hi]
context_hi: 1  # upper end of the random initial context
seed: 1  # seeds the initial contexts
history: 20000  # sensory inputs kept for a RESET at an input already passed (events)
