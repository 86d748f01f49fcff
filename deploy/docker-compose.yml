# bearingdx on one host.
#   docker-compose -f deploy/docker-compose.yml up -d               # the writer diagd alone
#   docker-compose -f deploy/docker-compose.yml --profile lb up -d  # + 2 read-only replicas,
#                                                                   #   nginx and Prometheus
# One database volume. The writer (service diagd) owns it read-write: it creates it from the
# shipped database, runs the regeneration jobs and activates their builds. The replicas mount
# the same volume read-only, never write it (--read-only) and load a newly activated build
# within 5 s (--reload-interval-s 5), so every diagd behind nginx serves the same build.
# nginx (deploy/nginx-grpc.conf) sends DatabaseAdmin to the writer only, without retry, and
# Diagnosis round robin to all three. Prometheus (deploy/prometheus.yml) scrapes every diagd.
# tests/deploy_compose_test.py checks this file with `docker-compose config`.
version: "3.8"

x-diagd: &diagd
  build:
    context: ..
    dockerfile: deploy/Dockerfile
  image: bearingdx:latest
  restart: unless-stopped
  healthcheck:
    test: ["CMD", "diagctl", "--server", "127.0.0.1:50051", "health"]
    interval: 10s
    timeout: 3s
    retries: 3
    start_period: 20s

# Settings every diagd shares (each is a diagd flag: BEARINGDX_<FLAG>).
x-diagd-env: &diagd-env
  BEARINGDX_LISTEN: 0.0.0.0:50051
  BEARINGDX_METRICS_LISTEN: 0.0.0.0:9464
  BEARINGDX_LOG_LEVEL: info
  # An idle DiagnoseStream is closed after this many seconds; nginx's stream timeouts
  # (400 s in nginx-grpc.conf) are longer, so diagd ends it with a status, not nginx.
  BEARINGDX_STREAM_IDLE_TIMEOUT_S: "300"

x-replica: &replica
  <<: *diagd
  profiles: ["lb"]
  environment:
    <<: *diagd-env
    # Open the database without ever writing it (no migration, no WAL switch); DatabaseAdmin
    # answers FAILED_PRECONDITION "read-only replica".
    BEARINGDX_READ_ONLY: "true"
    # Poll the file every 5 s and load a newly activated build without a restart.
    BEARINGDX_RELOAD_INTERVAL_S: "5"
  volumes:
    - bearingdx-data:/var/lib/bearingdx/data:ro
  depends_on:
    diagd:
      condition: service_healthy  # the writer has created the database

services:
  # The writer: the only diagd that writes the database (and the only one the default
  # profile starts).
  diagd:
    <<: *diagd
    environment:
      <<: *diagd-env
    ports:
      - "50051:50051"   # gRPC (direct; through nginx: 50052)
      - "9464:9464"     # Prometheus metrics
    volumes:
      - bearingdx-data:/var/lib/bearingdx/data

  diagd-replica-1:
    <<: *replica
  diagd-replica-2:
    <<: *replica

  lb:
    image: nginx:1.22
    profiles: ["lb"]
    restart: unless-stopped
    depends_on:
      diagd:
        condition: service_healthy
      diagd-replica-1:
        condition: service_healthy
      diagd-replica-2:
        condition: service_healthy
    ports:
      - "50052:50052"   # gRPC: DatabaseAdmin to the writer, Diagnosis to all
    volumes:
      - ./nginx-grpc.conf:/etc/nginx/conf.d/default.conf:ro

  prometheus:
    image: prom/prometheus:v2.42.0
    profiles: ["lb"]
    restart: unless-stopped
    command:
      - --config.file=/etc/prometheus/prometheus.yml
      - --storage.tsdb.path=/prometheus
      - --storage.tsdb.retention.time=15d
    ports:
      - "9090:9090"
    volumes:
      - ./prometheus.yml:/etc/prometheus/prometheus.yml:ro
      - ./prometheus-alerts.yml:/etc/prometheus/prometheus-alerts.yml:ro
      - prometheus-data:/prometheus

volumes:
  bearingdx-data:
  prometheus-data:
