# Read-only diagd replicas on the writer's database volume: they never write the file
# (--read-only: no migration, no WAL switch; DatabaseAdmin answers FAILED_PRECONDITION) and
# load a newly activated build within 5 s without a restart (--reload-interval-s). They run on
# the writer's node (pod affinity), where the ReadWriteOnce volume is attached and SQLite's
# shared memory works. Scale them with `kubectl scale deployment bearingdx-replicas`.
apiVersion: apps/v1
kind: Deployment
metadata:
  name: bearingdx-replicas
  labels:
    app.kubernetes.io/name: bearingdx
    app.kubernetes.io/component: replica
spec:
  replicas: 2
  selector:
    matchLabels:
      app.kubernetes.io/name: bearingdx
      app.kubernetes.io/component: replica
  template:
    metadata:
      labels:
        app.kubernetes.io/name: bearingdx
        app.kubernetes.io/component: replica
        bearingdx.io/diagnosis: "true"
      annotations:
        prometheus.io/scrape: "true"
        prometheus.io/port: "9464"
        prometheus.io/path: /metrics
    spec:
      terminationGracePeriodSeconds: 30
      affinity:
        podAffinity:
          requiredDuringSchedulingIgnoredDuringExecution:
            - labelSelector:
                matchLabels:
                  app.kubernetes.io/name: bearingdx
                  app.kubernetes.io/component: writer
              topologyKey: kubernetes.io/hostname
      securityContext:
        runAsNonRoot: true
        runAsUser: 10001
        fsGroup: 10001
      containers:
        - name: diagd
          image: bearingdx:latest
          imagePullPolicy: IfNotPresent
          command: ["diagd"]
          args:
            - --listen=0.0.0.0:50051
            - --metrics-listen=0.0.0.0:9464
            - --db=/var/lib/bearingdx/data/bearingdx.db
            - --read-only=true
            - --reload-interval-s=5
            - --threads=2
            - --stream-idle-timeout-s=300
            - --shutdown-grace-s=10
          ports:
            - name: grpc
              containerPort: 50051
            - name: metrics
              containerPort: 9464
          startupProbe:
            grpc:
              port: 50051
            periodSeconds: 5
            failureThreshold: 60
          readinessProbe:
            grpc:
              port: 50051
              service: bearingdx.v1.Diagnosis
            periodSeconds: 10
            failureThreshold: 2
          livenessProbe:
            grpc:
              port: 50051
            periodSeconds: 20
            timeoutSeconds: 5
            failureThreshold: 6
          resources:
            requests:
              cpu: "2"
              memory: 512Mi
            limits:
              memory: 2Gi
          volumeMounts:
            - name: data
              mountPath: /var/lib/bearingdx/data
              readOnly: true
      volumes:
        - name: data
          persistentVolumeClaim:
            claimName: bearingdx-data
            readOnly: true
