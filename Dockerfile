# Multi-stage image of lcplan-server on Debian 12 (bookworm). Build and test it with
#   deploy/image.sh build       (docker, podman or buildah, whichever works here; or `make image`)
#   deploy/image.sh test        (starts the server from the image, plans, scrapes, stops it)
# Run it (any server flag may follow the image name; it overrides the LCPLAN_* default below):
#   docker run -p 50051:50051 -p 9464:9464 lcplan-server:0.1.0 --max-inflight 4
#   docker run -v "$PWD/my-maps:/opt/lcplan/maps:ro" lcplan-server:0.1.0
#
# The build stage installs what deploy/install-deps.sh installs for a build (no test tools), builds
# with the tests and benchmarks off, bundles the shipped maps, and copies the stripped server and
# client, the map bundles and the committed models out, and the experiment configs with the .map
# files their trajectory check reads (/opt/lcplan/experiments: the Kubernetes experiment Job runs
# `lcplan experiment run --config paper.yaml` there, deploy/k8s/experiment).
ARG BUILD_BASE=debian:bookworm
ARG RUNTIME_BASE=debian:bookworm-slim

FROM ${BUILD_BASE} AS build
WORKDIR /src
COPY deploy/install-deps.sh deploy/install-deps.sh
RUN bash deploy/install-deps.sh --build-only && apt-get clean && rm -rf /var/lib/apt/lists/*
COPY . .
RUN make build BUILD_DIR=/src/build \
      CMAKE_FLAGS="-DLCPLAN_BUILD_TESTS=OFF -DLCPLAN_BUILD_BENCHMARKS=OFF" \
    && mkdir -p /opt/lcplan/bin /opt/lcplan/maps /opt/lcplan/models \
                /opt/lcplan/experiments/data/maps \
    && install -m 0755 -s build/bin/lcplan-server build/bin/lcplan /opt/lcplan/bin/ \
    && install -m 0644 bench/experiments/plot_experiment.py /opt/lcplan/bin/ \
    && install -m 0644 build/maps/*.lcmap /opt/lcplan/maps/ \
    && install -m 0644 models/*.lcm /opt/lcplan/models/ \
    && install -m 0644 bench/experiments/*.yaml /opt/lcplan/experiments/ \
    && install -m 0644 data/maps/*.map /opt/lcplan/experiments/data/maps/

FROM ${RUNTIME_BASE}
# libcairo2 is for the client's --png only (the server does not link it); it brings fontconfig and
# fonts-dejavu-core with it. libcpp-httplib0.11 is for the client's `lcplan web` only.
RUN apt-get update && apt-get install -y --no-install-recommends \
      libgrpc++1.51 libprotobuf32 libompl16 libcivetweb1 libprometheus-cpp-core1.0 \
      libprometheus-cpp-pull1.0 libspdlog1.10 libfmt9 libcairo2 zlib1g libabsl20220623 libssl3 \
      libyaml-cpp0.7 libcpp-httplib0.11 \
      tini \
    && apt-get clean && rm -rf /var/lib/apt/lists/* /var/cache/apt/*.bin \
    && groupadd --system --gid 10001 lcplan \
    && useradd --system --uid 10001 --gid 10001 --no-create-home --home-dir /nonexistent \
         --shell /usr/sbin/nologin lcplan
COPY --from=build /opt/lcplan /opt/lcplan
# Fail the build if a shared library is missing at run time, or the programs do not start (the
# two programs only: bin/ also holds the plot script, which is no executable).
RUN for b in /opt/lcplan/bin/lcplan-server /opt/lcplan/bin/lcplan; do \
      ! ldd "$b" | grep "not found" || exit 1; "$b" --help >/dev/null; done
# The defaults of the server's flags; a flag on the command line wins over its variable. Models
# (*.lcm) and map bundles (*.lcmap) are read from these two directories only: mount your own over
# them (read-only is enough; the server writes no file).
ENV LCPLAN_LISTEN=0.0.0.0:50051 \
    LCPLAN_METRICS_LISTEN=0.0.0.0:9464 \
    LCPLAN_MODELS=/opt/lcplan/models \
    LCPLAN_MAPS=/opt/lcplan/maps
USER 10001:10001
EXPOSE 50051 9464
STOPSIGNAL SIGTERM
# tini (PID 1) forwards SIGTERM to the server, which drains and exits 0.
ENTRYPOINT ["/usr/bin/tini", "--", "/opt/lcplan/bin/lcplan-server"]
CMD []
