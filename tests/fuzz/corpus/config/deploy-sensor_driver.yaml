# deploy/config/sensor_driver.yaml: every parameter of the sensor_driver service, as
# `sensor_driver --print-config` prints them (defaults: docs/services/sensor_driver.md), for the
# Docker deployment (docker-compose.yml mounts deploy/config read-only at
# /situated/deploy/config and starts `sensor_driver --config /situated/deploy/config/sensor_driver.yaml`).
# Command-line flags (--PARAM VALUE, --domain, --namespace, --lockstep) override this file.
# Empty strings are written "" (a bare empty value is YAML null and is rejected).

profile.beams: 24  # N, beams of the range profile (paper: 24)
profile.arc: 2.792526803190927  # rad, frontal arc of the profile (paper: 160 deg)
profile.range_min: 0.2  # m, readings are clamped up to this (paper: 0.2)
profile.range_max: 5  # m, readings are clamped down to this (paper: 5.0)
profile.sigma_beams: 1  # beams, std. dev. of the Gaussian filter across beams
profile.min_prominence: 0.3  # m, least prominence of a local maximum
profile.edge_beams: 2  # beams: a peak this close to an end of the arc, with no higher peak toward it, is judged by its other side alone (0: off)
profile.tie_margin: 0.2  # m, peaks within this of each other's height are a tie won by the preferred side (0: plain prominence)
profile.tie_prefers_right: true  # ties go to the right-hand peak (false: left-hand)
profile.sector_mean: false  # the profile (not the ranges) takes the mean of the scan's readings in a beam's sector (false: the nearest; beyond the paper)
