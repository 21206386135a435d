# Where the run lives and how to reach the store. For AWS S3 set RZERO_RUN to
# s3://YOUR-BUCKET/PREFIX, AWS_REGION to the bucket's region, and drop AWS_ENDPOINT and
# AWS_ALLOW_HTTP.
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
