# The actors: scale with `kubectl scale deployment rzero-actors --replicas N`.
apiVersion: apps/v1
kind: Deployment
metadata:
  name: rzero-actors
spec:
  replicas: 2
  selector:
    matchLabels:
      app: rzero-actor
  template:
    metadata:
      labels:
        app: rzero-actor
    spec:
      containers:
        - name: actor
          image: rzero:0.1.0
          args: ["actor", "--run", "$(RZERO_RUN)", "--threads", "1", "--cache", "/tmp/checkpoints"]
          envFrom:
            - configMapRef:
                name: rzero-run
            - secretRef:
                name: rzero-store
          resources:
            requests:
              cpu: "1"
              memory: 512Mi
