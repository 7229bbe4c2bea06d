# situated on Docker: one container per service, all from one image (deploy/docker/Dockerfile),
# and a one-shot `scenario` container that drives them through the scenario of `situated up`:
# learning at 49, 102 and 193 samples with test travels, then goals planned and executed, the
# results printed (docker compose logs scenario) and written to the volume situated-results;
# then it keeps serving goals. DDS stays on the host's loopback (network_mode: host), so
# `situated status`, `echo`, `goal` on the host (same domain) see the services.
#
#   docker compose up -d                        (Debian 12's compose 1.29: docker-compose up -d)
#   docker compose logs -f scenario             the scenario's results, then the plans of goals
#   situated status                             on the host: one line per service
#   http://127.0.0.1:8765/                       the robot live (the view; Foxglove: ws://127.0.0.1:8765/)
#   docker compose run --rm situated status     the same from the image (profile "tools")
#   docker compose run --rm situated goal --event 150 --sequence /situated/results/sequence.json
#   SITUATED_LOCKSTEP=0 docker compose up -d    real time (the robot at its own pace: ~7 min to
#                                               49 samples) instead of lock-step (~1 min in all)
#   SITUATED_DOMAIN=5 docker compose up -d      another DDS domain
#   SITUATED_SECURITY=$PWD/sec docker compose up -d
#                                               DDS Security (`situated security init $PWD/sec`
#                                               first; an absolute path, mounted read-only at
#                                               the same path; the host's tools then need it too)
#   docker compose down -v                      stop, and forget the robot's state and results
#
# Parameters: deploy/config/<service>.yaml (mounted read-only; edit, then `docker compose
# restart`): the parameters `situated up` starts the services with, so that the scenario here
# is the one of `situated up`. State: the Kohonen encoder's and the model trainer's (profiles,
# codebook, dataset, checkpoint) in the volume situated-state, kept across restarts; the
# scenario's results in situated-results (a second `up` finds them, prints them and serves goals
# on the state the services kept: --once).
# Health: every container's check is `situated status --service <its service>` (/health).

x-situated: &situated
  image: situated:latest
  build:
    context: .
    dockerfile: deploy/docker/Dockerfile
    network: host
  network_mode: host
  init: true
  working_dir: /situated
  restart: unless-stopped
  environment:
    SITUATED_DOMAIN: ${SITUATED_DOMAIN:-0}
    SITUATED_LOCKSTEP: ${SITUATED_LOCKSTEP:-1}
    SPDLOG_LEVEL: ${SPDLOG_LEVEL:-info}
    SITUATED_SECURITY: ${SITUATED_SECURITY:-}
  volumes:
    - ./deploy/config:/situated/deploy/config:ro
    - ${SITUATED_SECURITY:-./deploy/config}:${SITUATED_SECURITY:-/situated/no-security}:ro

x-situated-stateful: &situated-stateful
  <<: *situated
  volumes:
    - ./deploy/config:/situated/deploy/config:ro
    - ${SITUATED_SECURITY:-./deploy/config}:${SITUATED_SECURITY:-/situated/no-security}:ro
    - situated-state:/situated/state

x-health: &health
  interval: 10s
  timeout: 10s
  retries: 3
  start_period: 30s

services:
  world_simulator:
    <<: *situated
    command: ["/situated/bin/world_simulator", "--config", "/situated/deploy/config/world_simulator.yaml"]
    healthcheck:
      <<: *health
      test: ["CMD", "situated", "status", "--service", "world_simulator", "--wait", "5"]

  sensor_driver:
    <<: *situated
    command: ["/situated/bin/sensor_driver", "--config", "/situated/deploy/config/sensor_driver.yaml"]
    healthcheck:
      <<: *health
      test: ["CMD", "situated", "status", "--service", "sensor_driver", "--wait", "5"]

  branch_detector:
    <<: *situated
    command: ["/situated/bin/branch_detector", "--config", "/situated/deploy/config/branch_detector.yaml"]
    healthcheck:
      <<: *health
      test: ["CMD", "situated", "status", "--service", "branch_detector", "--wait", "5"]

  kohonen_encoder:
    <<: *situated-stateful
    command: ["/situated/bin/kohonen_encoder", "--config", "/situated/deploy/config/kohonen_encoder.yaml"]
    healthcheck:
      <<: *health
      test: ["CMD", "situated", "status", "--service", "kohonen_encoder", "--wait", "5"]

  model_trainer:
    <<: *situated-stateful
    command: ["/situated/bin/model_trainer", "--config", "/situated/deploy/config/model_trainer.yaml"]
    healthcheck:
      <<: *health
      test: ["CMD", "situated", "status", "--service", "model_trainer", "--wait", "5"]

  situator:
    <<: *situated
    command: ["/situated/bin/situator", "--config", "/situated/deploy/config/situator.yaml"]
    healthcheck:
      <<: *health
      test: ["CMD", "situated", "status", "--service", "situator", "--wait", "5"]

  chaotic_planner:
    <<: *situated
    command: ["/situated/bin/chaotic_planner", "--config", "/situated/deploy/config/chaotic_planner.yaml"]
    healthcheck:
      <<: *health
      test: ["CMD", "situated", "status", "--service", "chaotic_planner", "--wait", "5"]

  # Not a service: the scenario, once (restart "no"). It waits for the seven services on /health
  # and reads their clock from the world simulator's; under lock-step the branch detector holds
  # the robot until the scenario listens (the robot's services are "starting" until then). Then
  # it serves goals until stopped.
  scenario:
    <<: *situated
    restart: "no"
    depends_on: [world_simulator, sensor_driver, branch_detector, kohonen_encoder, model_trainer, situator, chaotic_planner]
    command: ["/situated/bin/situated", "scenario", "--run-dir", "/situated/results", "--once", "--serve", "-1",
              "--status-every", "0"]
    volumes:
      - ./deploy/config:/situated/deploy/config:ro
      - ${SITUATED_SECURITY:-./deploy/config}:${SITUATED_SECURITY:-/situated/no-security}:ro
      - situated-results:/situated/results
    healthcheck:
      test: ["NONE"]

  # Not a service: the live view (`situated view`), on the host's loopback: the page at
  # http://127.0.0.1:8765/ (the robot, its events, the services, the situator, the plans) and
  # ws://127.0.0.1:8765/ for Foxglove or Lichtblick. SITUATED_VIEW_PORT picks the port;
  # SITUATED_VIEW_BIND=0.0.0.0 opens it (and /goal) to the network. The map is the workspace of
  # deploy/config/world_simulator.yaml: keep the two alike.
  view:
    <<: *situated
    command: ["/situated/bin/situated", "view", "--port", "${SITUATED_VIEW_PORT:-8765}",
              "--bind", "${SITUATED_VIEW_BIND:-127.0.0.1}", "--workspace", "paper-room"]
    healthcheck:
      test: ["NONE"]

  # Not a service: the situated tool, `docker compose run --rm situated SUBCOMMAND ...` (status,
  # echo, goal; the scenario's results under /situated/results). Profile "tools": `up` leaves it.
  situated:
    <<: *situated
    profiles: ["tools"]
    restart: "no"
    entrypoint: ["/situated/bin/situated"]
    command: ["status"]
    volumes:
      - ./deploy/config:/situated/deploy/config:ro
      - ${SITUATED_SECURITY:-./deploy/config}:${SITUATED_SECURITY:-/situated/no-security}:ro
      - situated-results:/situated/results

volumes:
  situated-state:
  situated-results:
