# kubectl apply -k deploy/k8s/build   creates the volume and starts the shard Job;
# the merge Job is applied by build-database.sh once the shards are done.
apiVersion: kustomize.config.k8s.io/v1beta1
kind: Kustomization
resources:
  - shards-pvc.yaml
  - build-shards-job.yaml
