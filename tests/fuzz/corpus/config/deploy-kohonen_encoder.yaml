# deploy/config/kohonen_encoder.yaml: every parameter of the kohonen_encoder service, as
# `kohonen_encoder --print-config` prints them (defaults: docs/services/kohonen_encoder.md), for the
# Docker deployment (docker-compose.yml mounts deploy/config read-only at
# /situated/deploy/config and starts `kohonen_encoder --config /situated/deploy/config/kohonen_encoder.yaml`).
# Command-line flags (--PARAM VALUE, --domain, --namespace, --lockstep) override this file.
# Empty strings are written "" (a bare empty value is YAML null and is rejected).
# Differs from the defaults as `situated up` starts the encoder (train_after: the first trial
# size, 49) and in state_dir: the situated-state volume of docker-compose.yml.

lattice.dims: 3  # l, dimensions of the Kohonen lattice (paper: 3)
lattice.side: 6  # m, nodes per side (paper: 6)
train.rule: online  # online (Kohonen's rule, decaying rate and neighbourhood) or batch
train.init: pca  # pca (grid over the first l principal components) or random (samples)
train.metric: euclidean  # euclidean (the paper) or manhattan (L1, beyond the paper): the distance of the winner search, in training and in encoding (kept with the codebook)
train.epochs: 100  # passes over the profiles
train.alpha0: 0.5  # learning rate at the start (online rule)
train.alpha1: 0.01  # learning rate at the end (online rule)
train.sigma0: 3  # lattice units, neighbourhood width at the start
train.sigma1: 0.5  # lattice units, neighbourhood width at the end
train.seed: 1  # seeds the random initialisation and the shuffles
train_after: 49  # profiles collected before the map is trained
encoding.address_lo: 0.1  # sigmoid-range value of lattice coordinate 0
encoding.address_hi: 0.9  # sigmoid-range value of lattice coordinate m-1
encoding.distance_scale: 5  # m, travel distance mapped to address_hi
encoding.soft_address: 0  # m, > 0: p^r is the mean of the node addresses weighted by a Gaussian of this width around the winner's distance (beyond the paper); 0: the winner's address
encoding.terminal_flag: true  # the fifth sensory unit: a terminal-point flag
state_dir: /situated/state/kohonen_encoder  # keep profiles.rec and codebook.bin here (empty: memory only)
