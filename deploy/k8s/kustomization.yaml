# kubectl apply -k deploy/k8s   serves the database: the volume, the writer diagd, the
# read-only replicas and their Services. Building a database on the cluster (sharded):
# deploy/k8s/build/ (kubectl apply -k deploy/k8s/build, or build/build-database.sh).
apiVersion: kustomize.config.k8s.io/v1beta1
kind: Kustomization
resources:
  - data-pvc.yaml
  - diagd-writer.yaml
  - diagd-replicas.yaml
  - services.yaml
