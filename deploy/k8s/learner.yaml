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
      # SIGTERM (passed on by tini, the image's PID 1) ends the learner at once: the store always
      # holds a complete checkpoint, and the next learner redoes only the iteration in flight
      # once the lease (30 s) expires. The grace is a bound, not a wait.
      terminationGracePeriodSeconds: 15
      securityContext:
        runAsNonRoot: true
        runAsUser: 10001
        runAsGroup: 10001
      containers:
        - name: learner
          image: rzero:0.1.0
          args: ["learner", "--run", "$(RZERO_RUN)", "--game", "$(RZERO_GAME)", "--work", "/scratch/run"]
          env:
            # Touched at every renewal of the run's lease (a quarter of 30 s): the learner holds
            # the run and reaches the store.
            - name: RZERO_HEARTBEAT
              value: /scratch/heartbeat
          envFrom:
            - configMapRef:
                name: rzero-run
            - secretRef:
                name: rzero-store
          resources:
            requests:
              cpu: "2"
              memory: 2Gi
            limits:
              memory: 4Gi
          livenessProbe:
            exec:
              command: ["sh", "-c", "find /scratch/heartbeat -mmin -2 | grep -q ."]
            initialDelaySeconds: 120
            periodSeconds: 30
            failureThreshold: 4
          securityContext:
            allowPrivilegeEscalation: false
            capabilities:
              drop: ["ALL"]
          volumeMounts:
            - name: work
              mountPath: /scratch
      volumes:
        # The learner's working copy; the run itself is in the store.
        - name: work
          emptyDir: {}
