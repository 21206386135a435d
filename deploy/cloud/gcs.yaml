# A Google Cloud Storage bucket: use in place of k8s/config.yaml, and drop minio.yaml from the
# kustomization. The service account may create, read, list and delete objects in the bucket
# (roles/storage.objectUser). On GKE with Workload Identity leave the Secret empty: the pods
# then use the metadata server's credentials.
apiVersion: v1
kind: ConfigMap
metadata:
  name: rzero-run
data:
  RZERO_RUN: gs://YOUR-BUCKET/ttt
  RZERO_GAME: tictactoe
---
apiVersion: v1
kind: Secret
metadata:
  name: rzero-store
type: Opaque
stringData:
  # The content of the service account's JSON key file.
  GOOGLE_SERVICE_ACCOUNT_KEY: |
    {"type": "service_account", "client_email": "...", "private_key_id": "...", "private_key": "..."}
