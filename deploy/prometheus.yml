# Prometheus configuration for deploy/compose.yaml: scrapes /metrics of every lcplan-server
# replica (each listens on 9464 inside its container). For a local server instead, run
# `lcplan-server --metrics-listen 127.0.0.1:9464` and put 127.0.0.1:9464 in the targets.
# On Kubernetes use deploy/k8s/servicemonitor.yaml (Prometheus Operator). Checked offline by
# `promtool check config` (ctest: deploy_prometheus_config).
global:
  scrape_interval: 5s
  evaluation_interval: 15s
scrape_configs:
  - job_name: lcplan
    metrics_path: /metrics
    static_configs:
      - targets: ["lcplan-1:9464", "lcplan-2:9464"]
