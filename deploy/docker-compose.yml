# bearingdx on one host.
#   docker-compose -f deploy/docker-compose.yml up -d               # one diagd
#   docker-compose -f deploy/docker-compose.yml --profile lb up -d  # two diagd behind nginx
version: "3.8"

x-diagd: &diagd
  build:
    context: ..
    dockerfile: deploy/Dockerfile
  image: bearingdx:latest
  restart: unless-stopped
  environment:
    BEARINGDX_LISTEN: 0.0.0.0:50051
    BEARINGDX_METRICS_LISTEN: 0.0.0.0:9464
    BEARINGDX_LOG_LEVEL: info
  healthcheck:
    test: ["CMD", "diagctl", "--server", "127.0.0.1:50051", "health"]
    interval: 10s
    timeout: 3s
    retries: 3
    start_period: 20s

services:
  diagd:
    <<: *diagd
    ports:
      - "50051:50051"   # gRPC
      - "9464:9464"     # Prometheus metrics
    volumes:
      - bearingdx-data:/var/lib/bearingdx/data

  # Load-balanced profile: two replicas, each with its own database volume, behind nginx.
  diagd-a:
    <<: *diagd
    profiles: ["lb"]
    volumes:
      - bearingdx-data-a:/var/lib/bearingdx/data
  diagd-b:
    <<: *diagd
    profiles: ["lb"]
    volumes:
      - bearingdx-data-b:/var/lib/bearingdx/data
  lb:
    image: nginx:1.22
    profiles: ["lb"]
    restart: unless-stopped
    depends_on:
      diagd-a:
        condition: service_healthy
      diagd-b:
        condition: service_healthy
    ports:
      - "50052:50052"
    volumes:
      - ./nginx-grpc.conf:/etc/nginx/conf.d/default.conf:ro

volumes:
  bearingdx-data:
  bearingdx-data-a:
  bearingdx-data-b:
