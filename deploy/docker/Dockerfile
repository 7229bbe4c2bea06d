# situated: one image for every service and the situated tool. Build context: the repository root,
#   docker build --network host -f deploy/docker/Dockerfile -t situated:latest .   (or: docker compose build)
# Three stages, for the classic builder (docker-compose 1.29) as for BuildKit:
#   runtime-base  Debian 12, the shared libraries (install-deps.sh --run), the workspaces, the
#                 services' configs and the loopback DDS config: no compiler, no test tools
#   build         the build set (install-deps.sh --build) and the release build of the seven
#                 services and the situated tool only (no tests, no benchmarks)
#   runtime       runtime-base with the binaries of build in /situated/bin (the default target)
# deploy/docker/Dockerfile.prebuilt puts binaries built elsewhere (CI's build/release/bin) on
# runtime-base instead of compiling them again (deploy/docker/check.sh --binaries DIR).
# The .dockerignore at the repository root keeps build/, runs/ and .git out of the context.
# FROM debian:12: with no registry, deploy/docker/check.sh makes it with debootstrap.

FROM debian:12 AS runtime-base
ENV DEBIAN_FRONTEND=noninteractive
# The Debian packages first, in their own layer: rebuilt only when install-deps.sh changes. As
# root the script calls apt-get directly; it runs apt-get update itself and installs with
# --no-install-recommends.
COPY deploy/install-deps.sh /tmp/install-deps.sh
RUN bash /tmp/install-deps.sh --run && rm -rf /var/lib/apt/lists/* /tmp/install-deps.sh
WORKDIR /situated
COPY deploy/cyclonedds-loopback.xml deploy/cyclonedds-loopback.xml
COPY deploy/workspaces deploy/workspaces
COPY deploy/config deploy/config
# Every process of the image uses the loopback DDS configuration (with network_mode: host, lo
# is the host's); the same is compiled in, this one can be mounted over.
ENV CYCLONEDDS_URI=file:///situated/deploy/cyclonedds-loopback.xml
ENV PATH=/situated/bin:$PATH
# state/: the Kohonen encoder's and the model trainer's (named volume situated-state);
# results/: the scenario's (named volume situated-results).
RUN mkdir -p bin state results
CMD ["situated", "--help"]

FROM debian:12 AS build
ENV DEBIAN_FRONTEND=noninteractive
COPY deploy/install-deps.sh /tmp/install-deps.sh
RUN bash /tmp/install-deps.sh --build && rm -rf /var/lib/apt/lists/*
# The sources at /situated, as in the runtime image (the situated tool keeps its source
# directory for the plot scripts; workspaces are found under deploy/workspaces of the working
# directory).
WORKDIR /situated
COPY . /situated
# rm -rf build: never configure over a host build tree, even from a context without .dockerignore.
RUN rm -rf build \
 && cmake --preset release -DSITUATED_BUILD_TESTS=OFF -DSITUATED_BUILD_BENCH=OFF >/dev/null \
 && cmake --build --preset release --target situated world_simulator sensor_driver branch_detector \
      kohonen_encoder model_trainer situator chaotic_planner \
 && mkdir -p /out \
 && cd build/release/bin \
 && cp situated world_simulator sensor_driver branch_detector kohonen_encoder model_trainer situator chaotic_planner /out/ \
 && strip /out/*

FROM runtime-base AS runtime
COPY --from=build /out/ /situated/bin/
RUN situated --help >/dev/null && world_simulator --help >/dev/null
