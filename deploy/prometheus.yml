# Scrapes a local lcplan-server (`lcplan-server --metrics-listen 127.0.0.1:9464`) or the
# docker-compose service below.
global:
  scrape_interval: 5s
scrape_configs:
  - job_name: lcplan
    static_configs:
      - targets: ["lcplan:9464"]
