# Alert rules on diagd's metrics (server/metrics.h; README "Operations" explains each).
# `promtool check rules deploy/prometheus-alerts.yml` validates them (tests/deploy_compose_test.py).
groups:
  - name: bearingdx
    rules:
      - alert: DiagdDown
        expr: up{job="diagd"} == 0
        for: 1m
        annotations:
          summary: "diagd {{ $labels.instance }} does not answer its metrics scrape"
      - alert: DiagdNoActiveBuild
        expr: up{job="diagd"} == 1 unless on (instance) bearingdx_database_active
        for: 2m
        annotations:
          summary: "a diagd has no database build loaded (health NOT_SERVING)"
      - alert: DiagdReplicasServeDifferentBuilds
        # Replicas reload within --reload-interval-s; longer than a few minutes means one is stuck.
        expr: count(count by (bearing, version) (bearingdx_database_active)) > count(count by (bearing) (bearingdx_database_active))
        for: 5m
        annotations:
          summary: "diagd instances serve different database builds for one bearing"
      - alert: DiagdQueueNearlyFull
        expr: bearingdx_extractor_queue_depth > 0.8 * bearingdx_extractor_queue_capacity
        for: 2m
        annotations:
          summary: "{{ $labels.instance }}: the wait queue is over 80 % full (RESOURCE_EXHAUSTED next)"
      - alert: DiagdStreamsNearlyExhausted
        expr: bearingdx_diagnose_streams_open > 0.9 * bearingdx_diagnose_streams_max
        for: 5m
        annotations:
          summary: "{{ $labels.instance }}: over 90 % of --max-streams DiagnoseStreams are open"
      - alert: DiagdErrorsOnDiagnose
        expr: |
          sum by (instance) (rate(bearingdx_rpc_requests_total{method=~"Diagnose|DiagnoseStream",code=~"INTERNAL|UNAVAILABLE|RESOURCE_EXHAUSTED|DEADLINE_EXCEEDED"}[5m]))
            > 0.05 * sum by (instance) (rate(bearingdx_rpc_requests_total{method=~"Diagnose|DiagnoseStream"}[5m]))
        for: 5m
        annotations:
          summary: "{{ $labels.instance }}: over 5 % of windows fail on the server side"
      - alert: DiagdRegenerationFailed
        expr: delta(bearingdx_regeneration_jobs{role="writer",state="failed"}[1h]) > 0
        annotations:
          summary: "a regeneration job failed in the last hour (diagctl jobs list)"
      - alert: DiagdRegenerationStalled
        expr: bearingdx_regeneration_job_progress_ratio{role="writer"} < 1 and delta(bearingdx_regeneration_job_rows_done{role="writer"}[30m]) == 0
        for: 30m
        annotations:
          summary: "regeneration job {{ $labels.job_id }} wrote no row for 30 min"
      - alert: DiagdAdminSlow
        expr: |
          histogram_quantile(0.99, sum by (le, method) (rate(bearingdx_rpc_latency_seconds_bucket{method=~"StartRegeneration|GetJob|ListJobs|CancelJob|ActivateDatabase|DeleteDatabase"}[10m]))) > 2
        for: 10m
        annotations:
          summary: "DatabaseAdmin {{ $labels.method }} p99 latency over 2 s"
