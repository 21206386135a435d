# An Azure Blob Storage container: use in place of k8s/config.yaml, and drop minio.yaml from the
# kustomization. RZERO_RUN names the container (az://CONTAINER/PREFIX), the ConfigMap the
# storage account.
apiVersion: v1
kind: ConfigMap
metadata:
  name: rzero-run
data:
  RZERO_RUN: az://YOUR-CONTAINER/ttt
  RZERO_GAME: tictactoe
  AZURE_STORAGE_ACCOUNT_NAME: youraccount
---
# The account's access key (or instead AZURE_STORAGE_SAS_KEY, or a service principal's
# AZURE_CLIENT_ID, AZURE_CLIENT_SECRET and AZURE_TENANT_ID).
apiVersion: v1
kind: Secret
metadata:
  name: rzero-store
type: Opaque
stringData:
  AZURE_STORAGE_ACCOUNT_KEY: YOUR-ACCOUNT-KEY
