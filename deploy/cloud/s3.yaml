# An AWS S3 bucket: use in place of k8s/config.yaml, and drop minio.yaml from the
# kustomization. The key may read, write, list and delete under the run's prefix.
apiVersion: v1
kind: ConfigMap
metadata:
  name: rzero-run
data:
  RZERO_RUN: s3://YOUR-BUCKET/ttt
  RZERO_GAME: tictactoe
  AWS_REGION: eu-west-1
---
apiVersion: v1
kind: Secret
metadata:
  name: rzero-store
type: Opaque
stringData:
  AWS_ACCESS_KEY_ID: YOUR-ACCESS-KEY-ID
  AWS_SECRET_ACCESS_KEY: YOUR-SECRET-ACCESS-KEY
