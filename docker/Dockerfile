# mrslam in two stages on Debian bookworm: build with the project's own install script,
# then a runtime image with the binaries, the configs, the Cyclone XML and the scenarios.
# Both stages start from debian:bookworm, the one base image: deploy/compose-test.sh makes
# it with mmdebstrap from the machine's apt sources (there is no image registry here), and
# builds with the host's network for apt:
#   docker build --network host -f docker/Dockerfile -t mrslam .
FROM debian:bookworm AS build
COPY deploy/install-deps.sh /src/deploy/install-deps.sh
RUN /src/deploy/install-deps.sh
COPY . /src
WORKDIR /src
RUN cmake -S . -B /build -G Ninja -DCMAKE_BUILD_TYPE=Release \
      -DMRSLAM_BUILD_TESTS=OFF -DMRSLAM_BUILD_BENCHMARKS=OFF \
 && cmake --build /build \
 && cmake --install /build --prefix /opt/mrslam

FROM debian:bookworm AS runtime
# The shared libraries the binaries link (Cyclone DDS with its security plugins, Protobuf,
# spdlog/fmt, OpenSSL, cpp-httplib for the live view).
RUN apt-get update -qq \
 && apt-get install -y -qq --no-install-recommends \
      libddsc0debian libprotobuf32 libspdlog1.10 libfmt9 libssl3 libcpp-httplib0.11 \
 && rm -rf /var/lib/apt/lists/*
COPY --from=build /opt/mrslam /opt/mrslam
COPY deploy /opt/mrslam/deploy
ENV PATH=/opt/mrslam/bin:$PATH
# Relative paths in deploy/config (file://deploy/cyclonedds/..., deploy/scenarios) resolve here.
WORKDIR /opt/mrslam
# Outputs go under /data: docker/docker-compose.yml mounts each host's own volume there
# (/data/<robot>/ on a wheelchair, /data on the base station), so there is no VOLUME here.
RUN mkdir /data
