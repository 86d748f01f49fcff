# The writer diagd: the only process that writes the database. It creates it from the shipped
# database on first start, runs regeneration jobs (DatabaseAdmin, through Service
# bearingdx-writer) and activates their builds; the replicas load them. Exactly one pod, and
# never two at once (strategy Recreate): a second writer would resume the first one's jobs.
apiVersion: apps/v1
kind: Deployment
metadata:
  name: bearingdx-writer
  labels:
    app.kubernetes.io/name: bearingdx
    app.kubernetes.io/component: writer
spec:
  replicas: 1
  strategy:
    type: Recreate
  selector:
    matchLabels:
      app.kubernetes.io/name: bearingdx
      app.kubernetes.io/component: writer
  template:
    metadata:
      labels:
        app.kubernetes.io/name: bearingdx
        app.kubernetes.io/component: writer
        bearingdx.io/diagnosis: "true"  # behind Service bearingdx with the replicas
      annotations:
        prometheus.io/scrape: "true"
        prometheus.io/port: "9464"
        prometheus.io/path: /metrics
    spec:
      # Longer than --shutdown-grace-s: in-flight windows finish, a running job stops at its
      # next row and resumes at the next start.
      terminationGracePeriodSeconds: 30
      securityContext:
        runAsNonRoot: true
        runAsUser: 10001
        fsGroup: 10001
      containers:
        - name: diagd
          image: bearingdx:latest
          imagePullPolicy: IfNotPresent
          command: ["diagd"]
          # Every flag is in `diagd --help` (tests/deploy_k8s_test.py checks it).
          args:
            - --listen=0.0.0.0:50051
            - --metrics-listen=0.0.0.0:9464
            - --db=/var/lib/bearingdx/data/bearingdx.db
            - --default-db=/usr/local/share/bearingdx/default.db
            - --threads=2
            - --workers=2
            - --stream-idle-timeout-s=300
            - --shutdown-grace-s=10
          ports:
            - name: grpc
              containerPort: 50051
            - name: metrics
              containerPort: 9464
          # grpc.health.v1.Health: SERVING once a build is loaded, NOT_SERVING while shutting
          # down. The first start copies and loads the shipped database: up to 5 min.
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
      volumes:
        - name: data
          persistentVolumeClaim:
            claimName: bearingdx-data
