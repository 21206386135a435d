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
      # SIGTERM (passed on by tini, the image's PID 1) ends an actor at once, losing only the
      # games in flight.
      terminationGracePeriodSeconds: 15
      securityContext:
        runAsNonRoot: true
        runAsUser: 10001
        runAsGroup: 10001
      containers:
        - name: actor
          image: rzero:0.1.0
          args: ["actor", "--run", "$(RZERO_RUN)", "--threads", "1", "--cache", "/scratch/checkpoints"]
          env:
            # Touched between chunks and while the actor waits for a network (each time it has
            # read the run's state from the store). Raise the probe's -mmin past the time one
            # chunk of games takes (tic-tac-toe: seconds; 9x9 Go: minutes).
            - name: RZERO_HEARTBEAT
              value: /scratch/heartbeat
          envFrom:
            - configMapRef:
                name: rzero-run
            - secretRef:
                name: rzero-store
          resources:
            requests:
              cpu: "1"
              memory: 512Mi
            limits:
              memory: 1Gi
          livenessProbe:
            exec:
              command: ["sh", "-c", "find /scratch/heartbeat -mmin -10 | grep -q ."]
            initialDelaySeconds: 120
            periodSeconds: 60
            failureThreshold: 3
          securityContext:
            allowPrivilegeEscalation: false
            capabilities:
              drop: ["ALL"]
          volumeMounts:
            - name: scratch
              mountPath: /scratch
      volumes:
        - name: scratch
          emptyDir: {}
