# The one learner: one replica, and a rollout stops the old pod before starting the new one
# (a second learner would be refused by the run's lease anyway).
apiVersion: apps/v1
kind: Deployment
metadata:
  name: rzero-learner
spec:
  replicas: 1
  strategy:
    type: Recreate
  selector:
    matchLabels:
      app: rzero-learner
  template:
    metadata:
      labels:
        app: rzero-learner
    spec:
      containers:
        - name: learner
          image: rzero:0.1.0
          args: ["learner", "--run", "$(RZERO_RUN)", "--game", "$(RZERO_GAME)", "--work", "/scratch/run"]
          envFrom:
            - configMapRef:
                name: rzero-run
            - secretRef:
                name: rzero-store
          resources:
            requests:
              cpu: "2"
              memory: 2Gi
          volumeMounts:
            - name: work
              mountPath: /scratch
      volumes:
        # The learner's working copy; the run itself is in the store.
        - name: work
          emptyDir: {}
