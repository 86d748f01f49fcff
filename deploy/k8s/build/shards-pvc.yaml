# Shared volume for the shard files and the merged database. Every shard pod writes its own
# file, so ReadWriteMany storage is needed when the pods land on different nodes (NFS, CephFS,
# a cloud file store); about 1 MB per 1000 rows.
apiVersion: v1
kind: PersistentVolumeClaim
metadata:
  name: bearingdx-shards
  labels:
    app.kubernetes.io/name: bearingdx
spec:
  accessModes: ["ReadWriteMany"]
  resources:
    requests:
      storage: 1Gi
