# situated on Docker (issue 6): one container per service, all from one image
# (deploy/docker/Dockerfile), real time (no --lockstep), DDS on the host's loopback.
#
#   docker-compose build                    # the image situated:latest (several minutes on 2 cores)
#   docker-compose up -d                    # the seven services
#   docker-compose run --rm status          # `situated status`: one line per service (profile "tools")
#   docker-compose logs -f branch_detector
#   SITUATED_DOMAIN=5 SPDLOG_LEVEL=debug docker-compose up -d
#
# Parameters: deploy/config/<service>.yaml (mounted read-only; edit, then `docker-compose restart`).
# The Kohonen encoder's and the model trainer's state (profiles, codebook, dataset, checkpoint)
# lives in the named volume situated-state, under /situated/state/<service>.
# network_mode: host, so that the services (and `situated` on the host, same domain) meet on
# the host's lo interface, as deploy/cyclonedds-loopback.xml asks.
version: "3.8"

x-situated: &situated
  image: situated:latest
  build:
    context: .
    dockerfile: deploy/docker/Dockerfile
  network_mode: host
  working_dir: /situated
  restart: unless-stopped
  environment:
    CYCLONEDDS_URI: file:///situated/deploy/cyclonedds-loopback.xml
    SPDLOG_LEVEL: ${SPDLOG_LEVEL:-info}
  volumes:
    - ./deploy/cyclonedds-loopback.xml:/situated/deploy/cyclonedds-loopback.xml:ro
    - ./deploy/config:/situated/deploy/config:ro

x-situated-stateful: &situated-stateful
  <<: *situated
  volumes:
    - ./deploy/cyclonedds-loopback.xml:/situated/deploy/cyclonedds-loopback.xml:ro
    - ./deploy/config:/situated/deploy/config:ro
    - situated-state:/situated/state

services:
  world_simulator:
    <<: *situated
    command: ["build/release/bin/world_simulator", "--config", "/situated/deploy/config/world_simulator.yaml", "--domain", "${SITUATED_DOMAIN:-0}"]

  sensor_driver:
    <<: *situated
    command: ["build/release/bin/sensor_driver", "--config", "/situated/deploy/config/sensor_driver.yaml", "--domain", "${SITUATED_DOMAIN:-0}"]

  branch_detector:
    <<: *situated
    command: ["build/release/bin/branch_detector", "--config", "/situated/deploy/config/branch_detector.yaml", "--domain", "${SITUATED_DOMAIN:-0}"]

  kohonen_encoder:
    <<: *situated-stateful
    command: ["build/release/bin/kohonen_encoder", "--config", "/situated/deploy/config/kohonen_encoder.yaml", "--domain", "${SITUATED_DOMAIN:-0}"]

  model_trainer:
    <<: *situated-stateful
    command: ["build/release/bin/model_trainer", "--config", "/situated/deploy/config/model_trainer.yaml", "--domain", "${SITUATED_DOMAIN:-0}"]

  situator:
    <<: *situated
    command: ["build/release/bin/situator", "--config", "/situated/deploy/config/situator.yaml", "--domain", "${SITUATED_DOMAIN:-0}"]

  chaotic_planner:
    <<: *situated
    command: ["build/release/bin/chaotic_planner", "--config", "/situated/deploy/config/chaotic_planner.yaml", "--domain", "${SITUATED_DOMAIN:-0}"]

  # Not a service: `docker-compose run --rm status` (exit 0 when every service is ready).
  # Only started when asked for (profile "tools"; `docker-compose up` leaves it alone).
  status:
    <<: *situated
    profiles: ["tools"]
    restart: "no"
    command: ["build/release/bin/situated", "status", "--domain", "${SITUATED_DOMAIN:-0}"]

volumes:
  situated-state:
