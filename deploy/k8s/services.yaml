# Diagnosis: every ready diagd (writer and replicas). A ClusterIP Service balances connections,
# not calls: a gRPC client that keeps one channel sticks to one pod. bearingdx-headless gives
# clients every pod's address for per-call round robin (grpc target
# dns:///bearingdx-headless:50051 with the round_robin policy).
apiVersion: v1
kind: Service
metadata:
  name: bearingdx
  labels:
    app.kubernetes.io/name: bearingdx
spec:
  selector:
    app.kubernetes.io/name: bearingdx
    bearingdx.io/diagnosis: "true"
  ports:
    - name: grpc
      port: 50051
      targetPort: grpc
      appProtocol: grpc
---
apiVersion: v1
kind: Service
metadata:
  name: bearingdx-headless
  labels:
    app.kubernetes.io/name: bearingdx
spec:
  clusterIP: None
  selector:
    app.kubernetes.io/name: bearingdx
    bearingdx.io/diagnosis: "true"
  ports:
    - name: grpc
      port: 50051
      targetPort: grpc
      appProtocol: grpc
---
# DatabaseAdmin (diagctl db ..., jobs ...): the writer alone. Replicas refuse it.
apiVersion: v1
kind: Service
metadata:
  name: bearingdx-writer
  labels:
    app.kubernetes.io/name: bearingdx
    app.kubernetes.io/component: writer
spec:
  selector:
    app.kubernetes.io/name: bearingdx
    app.kubernetes.io/component: writer
  ports:
    - name: grpc
      port: 50051
      targetPort: grpc
      appProtocol: grpc
---
# Every diagd's /metrics, for a Prometheus that discovers endpoints (the pods also carry the
# prometheus.io/* annotations).
apiVersion: v1
kind: Service
metadata:
  name: bearingdx-metrics
  labels:
    app.kubernetes.io/name: bearingdx
  annotations:
    prometheus.io/scrape: "true"
    prometheus.io/port: "9464"
    prometheus.io/path: /metrics
spec:
  clusterIP: None
  selector:
    app.kubernetes.io/name: bearingdx
    bearingdx.io/diagnosis: "true"
  ports:
    - name: metrics
      port: 9464
      targetPort: metrics
