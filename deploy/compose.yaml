# Two lcplan-server replicas and Prometheus on one machine (build the image first:
# deploy/image.sh build, or let compose build it):
#   docker compose -f deploy/compose.yaml up
# Clients balance over both with the service config (round_robin, retries):
#   build/bin/lcplan plan --server 127.0.0.1:50051,127.0.0.1:50052 ...
# Ports are published on the loopback address only. Checked against the compose spec by ctest.
x-lcplan: &lcplan
  image: lcplan-server:0.1.0
  # The image's defaults (LCPLAN_* variables) listen on 0.0.0.0 inside the container; add flags
  # here to override them, e.g. --max-inflight=2.
  command: ["--max-inflight=2", "--max-budget-ms=60000"]
  user: "10001:10001"
  read_only: true
  cap_drop: [ALL]
  security_opt: ["no-new-privileges:true"]
  stop_signal: SIGTERM
  stop_grace_period: 30s
  healthcheck:
    test: ["CMD", "/opt/lcplan/bin/lcplan", "health", "--server", "127.0.0.1:50051"]
    interval: 5s
    timeout: 3s
    retries: 3
    start_period: 60s
services:
  lcplan-1:
    <<: *lcplan
    build: {context: .., dockerfile: Dockerfile}
    ports: ["127.0.0.1:50051:50051", "127.0.0.1:9464:9464"]
  lcplan-2:
    <<: *lcplan
    depends_on: [lcplan-1]
    ports: ["127.0.0.1:50052:50051", "127.0.0.1:9465:9464"]
  prometheus:
    image: prom/prometheus:v2.45.0
    volumes: ["./prometheus.yml:/etc/prometheus/prometheus.yml:ro"]
    ports: ["127.0.0.1:9090:9090"]
