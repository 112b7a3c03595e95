# Two lcplan-server replicas and Prometheus on one machine:
#   docker compose -f deploy/compose.yaml up --build
# A client balances over both: lcplan plan --server 127.0.0.1:50051,127.0.0.1:50052 ...
services:
  lcplan:
    build: {context: .., dockerfile: Dockerfile}
    image: lcplan-server:0.1.0
    ports: ["50051:50051", "9464:9464"]
    stop_grace_period: 30s
  lcplan-2:
    image: lcplan-server:0.1.0
    depends_on: [lcplan]
    ports: ["50052:50051", "9465:9464"]
    stop_grace_period: 30s
  prometheus:
    image: prom/prometheus:v2.45.0
    volumes: ["./prometheus.yml:/etc/prometheus/prometheus.yml:ro"]
    ports: ["9090:9090"]
