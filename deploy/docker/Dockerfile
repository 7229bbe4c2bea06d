# situated: one image for every service (issue 6). Build context: the repository root,
#   docker build -f deploy/docker/Dockerfile -t situated .      (or: docker-compose build)
# The .dockerignore at the repository root keeps build/ and runs/ out of the context: a host
# build tree would carry a CMakeCache.txt made for another source directory.
FROM debian:12

ENV DEBIAN_FRONTEND=noninteractive
WORKDIR /situated

# The Debian packages first, in their own layer: rebuilt only when install-deps.sh changes.
# As root the script calls apt-get directly (no sudo); it runs apt-get update itself and
# installs with --no-install-recommends.
COPY deploy/install-deps.sh /situated/deploy/install-deps.sh
RUN bash deploy/install-deps.sh && rm -rf /var/lib/apt/lists/*

COPY . /situated
# rm -rf build: never configure over a host build tree, even from a context without .dockerignore.
RUN rm -rf build \
 && cmake --preset release \
 && cmake --build --preset release \
 && test -x build/release/bin/world_simulator && test -x build/release/bin/situated

# Every process of the image uses the loopback DDS configuration (docker-compose.yml mounts
# deploy/cyclonedds-loopback.xml over this path read-only; with network_mode: host, lo is the host's).
ENV CYCLONEDDS_URI=file:///situated/deploy/cyclonedds-loopback.xml
ENV PATH=/situated/build/release/bin:$PATH

CMD ["build/release/bin/situated", "--help"]
