# Where the run lives and how to reach the store: here the MinIO of minio.yaml. For a cloud
# bucket (AWS S3, Google Cloud Storage, Azure) use one of ../cloud/*.yaml instead.
apiVersion: v1
kind: ConfigMap
metadata:
  name: rzero-run
data:
  RZERO_RUN: s3://rzero/ttt
  RZERO_GAME: tictactoe
  AWS_ENDPOINT: http://minio:9000
  AWS_REGION: us-east-1
  AWS_ALLOW_HTTP: "true"
---
# The store's credentials (MinIO's root user here; use a key limited to the bucket).
apiVersion: v1
kind: Secret
metadata:
  name: rzero-store
type: Opaque
stringData:
  AWS_ACCESS_KEY_ID: rzero-access
  AWS_SECRET_ACCESS_KEY: change-me-please
