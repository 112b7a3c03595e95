# Multi-stage image of lcplan-server on Debian 12 (bookworm).
#   docker build -t lcplan-server:0.1.0 .
#   docker run -p 50051:50051 -p 9464:9464 lcplan-server:0.1.0
# The build stage installs exactly what deploy/install-deps.sh installs, builds with the tests off,
# bundles the shipped maps and copies the server, its maps and the committed models out.
FROM debian:bookworm AS build
WORKDIR /src
COPY deploy/install-deps.sh deploy/install-deps.sh
RUN bash deploy/install-deps.sh && rm -rf /var/lib/apt/lists/*
COPY . .
RUN make build BUILD_DIR=/src/build CMAKE_FLAGS="-DLCPLAN_BUILD_TESTS=OFF -DLCPLAN_BUILD_BENCHMARKS=OFF" \
    && mkdir -p /opt/lcplan/bin /opt/lcplan/maps /opt/lcplan/models \
    && cp build/bin/lcplan-server build/bin/lcplan /opt/lcplan/bin/ \
    && cp build/maps/*.lcmap /opt/lcplan/maps/ \
    && cp models/*.lcm /opt/lcplan/models/

FROM debian:bookworm-slim
RUN apt-get update && apt-get install -y --no-install-recommends \
      libgrpc++1.51 libprotobuf32 libompl16 libcivetweb1 libprometheus-cpp-core1.0 \
      libprometheus-cpp-pull1.0 libspdlog1.10 libfmt9 libpng16-16 zlib1g libabsl20220623 tini \
    && rm -rf /var/lib/apt/lists/* && useradd -r -u 10001 lcplan
COPY --from=build /opt/lcplan /opt/lcplan
# Fail the build if a shared library is missing at run time.
RUN ! ldd /opt/lcplan/bin/lcplan-server | grep "not found"
USER 10001
EXPOSE 50051 9464
STOPSIGNAL SIGTERM
ENTRYPOINT ["/usr/bin/tini", "--", "/opt/lcplan/bin/lcplan-server", \
            "--listen=0.0.0.0:50051", "--metrics-listen=0.0.0.0:9464", \
            "--models=/opt/lcplan/models", "--maps=/opt/lcplan/maps"]
