# Prometheus for the compose profile "lb" (deploy/docker-compose.yml): scrapes every diagd's
# --metrics-listen endpoint (BEARINGDX_METRICS_LISTEN, port 9464) and evaluates the alert
# rules of prometheus-alerts.yml. The targets must be the compose file's diagd services
# (tests/deploy_compose_test.py checks it; `promtool check config` validates this file).
global:
  scrape_interval: 15s       # how often every diagd is scraped
  evaluation_interval: 15s   # how often the alert rules run
  scrape_timeout: 5s         # a scrape samples the job table: far below this

rule_files:
  - prometheus-alerts.yml

scrape_configs:
  - job_name: diagd
    metrics_path: /metrics
    static_configs:
      # The writer owns the database and runs the regeneration jobs.
      - targets: ["diagd:9464"]
        labels:
          role: writer
      # Read-only replicas on the same volume.
      - targets: ["diagd-replica-1:9464", "diagd-replica-2:9464"]
        labels:
          role: replica
