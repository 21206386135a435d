# kubectl apply -k deploy/k8s  (minio.yaml: a store inside the cluster; drop it for a cloud bucket)
apiVersion: kustomize.config.k8s.io/v1beta1
kind: Kustomization
resources:
  - config.yaml
  - minio.yaml
  - learner.yaml
  - actors.yaml
