# Joins the shard files of build-shards-job.yaml into one database (bdxtool merge-shards),
# written to /shards/bearingdx.db only once complete. Apply it after the shard Job completes
# (deploy/k8s/build/build-database.sh waits for that). merge-shards refuses a missing, repeated or
# unfinished shard, and shards of different specs, before it writes anything.
apiVersion: batch/v1
kind: Job
metadata:
  name: bearingdx-merge-shards
  labels:
    app.kubernetes.io/name: bearingdx
    app.kubernetes.io/component: database-merge
spec:
  backoffLimit: 2
  template:
    metadata:
      labels:
        app.kubernetes.io/name: bearingdx
        app.kubernetes.io/component: database-merge
    spec:
      restartPolicy: Never
      securityContext:
        runAsNonRoot: true
        runAsUser: 10001
        fsGroup: 10001
      containers:
        - name: merge-shards
          image: bearingdx:latest
          imagePullPolicy: IfNotPresent
          command: ["bdxtool"]
          args:
            - merge-shards
            - --out=/shards/bearingdx.db
            - --force
            - /shards/shard-0.db
            - /shards/shard-1.db
            - /shards/shard-2.db
            - /shards/shard-3.db
            - /shards/shard-4.db
            - /shards/shard-5.db
            - /shards/shard-6.db
            - /shards/shard-7.db
          resources:
            requests:
              cpu: "1"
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
