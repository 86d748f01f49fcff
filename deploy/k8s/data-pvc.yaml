# The database volume diagd serves from. The writer mounts it read-write; the read-only replicas
# mount it read-only on the same node (diagd-replicas.yaml's pod affinity): SQLite's WAL needs
# every process that opens the file on one host (shared memory), so this is ReadWriteOnce
# block or local storage, not a network file system. About 1 MB per 1000 rows, plus room for
# the builds kept for rollback (diagctl db delete reclaims them).
apiVersion: v1
kind: PersistentVolumeClaim
metadata:
  name: bearingdx-data
  labels:
    app.kubernetes.io/name: bearingdx
    app.kubernetes.io/component: database
spec:
  accessModes: ["ReadWriteOnce"]
  resources:
    requests:
      storage: 2Gi
