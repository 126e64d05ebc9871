# rotor-design on Kubernetes: the coordinator as a single-replica StatefulSet (one
# SQLite writer per database), the workers as a Deployment scaled on the number
# of ready jobs. Build and load the image as `rotor-design:0.1.0` (see
# docs/deploy.md); replace the token before applying.
#
# Validated offline in CI against the Kubernetes OpenAPI schemas (.ci/deploy-checks).
apiVersion: v1
kind: Secret
metadata:
  name: rotor-token
  labels: { app.kubernetes.io/part-of: rotor-design }
type: Opaque
stringData:
  # At least 16 characters; e.g. `openssl rand -hex 24`.
  token: replace-with-a-long-random-token
---
apiVersion: v1
kind: Service
metadata:
  name: rotor-server
  labels: { app: rotor-server, app.kubernetes.io/part-of: rotor-design }
spec:
  selector: { app: rotor-server }
  ports:
    - { name: http, port: 8750, targetPort: http }
---
apiVersion: apps/v1
kind: StatefulSet
metadata:
  name: rotor-server
  labels: { app: rotor-server, app.kubernetes.io/part-of: rotor-design }
spec:
  serviceName: rotor-server
  replicas: 1
  selector: { matchLabels: { app: rotor-server } }
  template:
    metadata: { labels: { app: rotor-server } }
    spec:
      # The image's `rotor` user (uid/gid 10001, deploy/Containerfile); fsGroup
      # makes the volume writable by it, so the server can create rotor.db.
      securityContext:
        runAsNonRoot: true
        runAsUser: 10001
        runAsGroup: 10001
        fsGroup: 10001
        fsGroupChangePolicy: OnRootMismatch
        seccompProfile: { type: RuntimeDefault }
      terminationGracePeriodSeconds: 30
      containers:
        - name: server
          image: rotor-design:0.1.0
          imagePullPolicy: IfNotPresent
          args: ["rotor-server", "--db", "/var/lib/rotor/rotor.db", "--bind", "0.0.0.0:8750"]
          env:
            - name: ROTOR_TOKEN
              valueFrom: { secretKeyRef: { name: rotor-token, key: token } }
          ports: [{ name: http, containerPort: 8750 }]
          readinessProbe:
            httpGet: { path: /healthz, port: http }
            periodSeconds: 5
            failureThreshold: 2
          livenessProbe:
            httpGet: { path: /healthz, port: http }
            initialDelaySeconds: 10
            periodSeconds: 20
            timeoutSeconds: 5
            failureThreshold: 3
          # The coordinator solves each approximate subproblem itself: one core
          # keeps a few hundred workers busy (docs/deploy.md).
          resources:
            requests: { cpu: "1", memory: 256Mi }
            limits: { cpu: "2", memory: 1Gi }
          securityContext:
            allowPrivilegeEscalation: false
            readOnlyRootFilesystem: true
            capabilities: { drop: ["ALL"] }
          volumeMounts: [{ name: data, mountPath: /var/lib/rotor }]
  volumeClaimTemplates:
    - metadata: { name: data }
      spec:
        accessModes: ["ReadWriteOnce"]
        resources: { requests: { storage: 1Gi } }
---
apiVersion: apps/v1
kind: Deployment
metadata:
  name: rotor-worker
  labels: { app: rotor-worker, app.kubernetes.io/part-of: rotor-design }
spec:
  replicas: 2
  selector: { matchLabels: { app: rotor-worker } }
  template:
    metadata: { labels: { app: rotor-worker } }
    spec:
      securityContext:
        runAsNonRoot: true
        runAsUser: 10001
        runAsGroup: 10001
        seccompProfile: { type: RuntimeDefault }
      # SIGTERM: the worker finishes or gives back the job in hand, then exits.
      terminationGracePeriodSeconds: 60
      containers:
        - name: worker
          image: rotor-design:0.1.0
          imagePullPolicy: IfNotPresent
          args: ["rotor-worker", "--server", "http://rotor-server:8750", "--concurrency", "1"]
          env:
            - name: ROTOR_TOKEN
              valueFrom: { secretKeyRef: { name: rotor-token, key: token } }
          # One analysis at a time, single-threaded: one core each.
          resources:
            requests: { cpu: "1", memory: 128Mi }
            limits: { cpu: "1", memory: 512Mi }
          # The worker has no port; it is alive while its process runs.
          livenessProbe:
            exec: { command: ["rotor-worker", "--version"] }
            periodSeconds: 60
          securityContext:
            allowPrivilegeEscalation: false
            readOnlyRootFilesystem: true
            capabilities: { drop: ["ALL"] }
---
# Voluntary disruptions (node drains) take at most a quarter of the workers at a
# time; a job whose worker goes is leased again when its lease expires.
apiVersion: policy/v1
kind: PodDisruptionBudget
metadata:
  name: rotor-worker
spec:
  maxUnavailable: 25%
  selector: { matchLabels: { app: rotor-worker } }
---
# The single coordinator: a drain must wait for an operator (a restart resumes
# every study, but a drain should not take it by surprise).
apiVersion: policy/v1
kind: PodDisruptionBudget
metadata:
  name: rotor-server
spec:
  maxUnavailable: 0
  selector: { matchLabels: { app: rotor-server } }
---
# Only the workers and the ingress controller's namespace reach the coordinator.
apiVersion: networking.k8s.io/v1
kind: NetworkPolicy
metadata:
  name: rotor-server
spec:
  podSelector: { matchLabels: { app: rotor-server } }
  policyTypes: ["Ingress"]
  ingress:
    - from:
        - podSelector: { matchLabels: { app: rotor-worker } }
        - namespaceSelector:
            matchLabels: { kubernetes.io/metadata.name: ingress-nginx }
      ports: [{ port: 8750, protocol: TCP }]
---
# Workers scale on the coordinator's ready-job count, `rotor_jobs{state="ready"}`
# on /metrics, exposed to the HPA as the external metric `rotor_jobs_ready` (e.g.
# by prometheus-adapter: docs/deploy.md): one worker per 4 ready jobs, 1 to 64.
apiVersion: autoscaling/v2
kind: HorizontalPodAutoscaler
metadata:
  name: rotor-worker
spec:
  scaleTargetRef: { apiVersion: apps/v1, kind: Deployment, name: rotor-worker }
  minReplicas: 1
  maxReplicas: 64
  metrics:
    - type: External
      external:
        metric:
          name: rotor_jobs_ready
        target: { type: AverageValue, averageValue: "4" }
  behavior:
    scaleDown:
      stabilizationWindowSeconds: 300
