# Builds the damage database in SHARDS pieces in parallel: a Kubernetes Indexed Job, one pod
# per shard. Each pod runs `bdxtool build-shard`, which takes its shard index from
# JOB_COMPLETION_INDEX (set by Kubernetes for Indexed Jobs) and writes
# /shards/shard-<index>.db on the shared volume. A pod that dies (node drained, OOM) restarts
# in place and resumes from the rows its shard already committed (shard-<index>.db.building).
# When the Job completes, merge-job.yaml joins the shards. See deploy/k8s/README.md.
#
# The shard count appears three times and must agree: completions, parallelism and
# --shard-count (tests/deploy_k8s_test.py checks it).
apiVersion: batch/v1
kind: Job
metadata:
  name: bearingdx-build-shards
  labels:
    app.kubernetes.io/name: bearingdx
    app.kubernetes.io/component: database-build
spec:
  completionMode: Indexed
  completions: 8
  parallelism: 8
  backoffLimit: 16
  template:
    metadata:
      labels:
        app.kubernetes.io/name: bearingdx
        app.kubernetes.io/component: database-build
    spec:
      restartPolicy: OnFailure
      securityContext:
        runAsNonRoot: true
        runAsUser: 10001
        fsGroup: 10001
      containers:
        - name: build-shard
          image: bearingdx:latest
          imagePullPolicy: IfNotPresent
          command: ["bdxtool"]
          # The shipped default database's spec: deploy/default-db.args, with the calibration
          # file's path in the image (tests/deploy_k8s_test.py checks that they agree).
          args:
            - build-shard
            - --shard-count=8
            - --out=/shards/shard-$(JOB_COMPLETION_INDEX).db
            - --threads=2
            - --bearing=6205-2RS
            - --widths=0.001:2:0.001
            - --rpm=1797,1772,1750,1730
            - --locations=inner,outer,ball
            - --depth-mm=0.2794
            - --duration=1
            - --fs=12000
            - --healthy-rows=50
            - --seed=1
            - --outer-angles-deg=0,90,180
            - --version=6205-2RS-paper-grid-9
            - --calibration=/usr/local/share/bearingdx/calibration/normal-97-part1-v4.json
            - --force
          resources:
            requests:
              cpu: "2"
              memory: 256Mi
            limits:
              memory: 1Gi
          volumeMounts:
            - name: shards
              mountPath: /shards
      volumes:
        - name: shards
          persistentVolumeClaim:
            claimName: bearingdx-shards
