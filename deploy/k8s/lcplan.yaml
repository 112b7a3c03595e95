# lcplan-server on Kubernetes (apply with `kubectl apply -k deploy/k8s`, see kustomization.yaml):
# - a Deployment whose pods meet the "restricted" Pod Security Standard (non-root fixed uid/gid,
#   seccomp RuntimeDefault, no privilege escalation, every capability dropped, read-only root:
#   the server writes no file), with native gRPC probes and spread over nodes and zones;
# - a headless Service for client-side round_robin: clients dial
#   dns:///lcplan-headless.<namespace>.svc.cluster.local:50051 with deploy/service-config.json;
# - a ClusterIP Service for the metrics port (labelled for a ServiceMonitor, servicemonitor.yaml);
# - a PodDisruptionBudget. The replica count belongs to the HorizontalPodAutoscaler (hpa.yaml).
# Each plan is CPU-bound for its whole budget, so a pod requests 2 CPUs and runs --max-inflight 2
# (capacity = cores); a plan beyond that waits at most --admission-wait-ms (50 ms) for a slot,
# then is refused with RESOURCE_EXHAUSTED, and the service config's retry policy sends it to
# another replica after a backoff.
apiVersion: apps/v1
kind: Deployment
metadata:
  name: lcplan
  labels: {app.kubernetes.io/name: lcplan, app.kubernetes.io/component: server}
spec:
  revisionHistoryLimit: 5
  strategy:
    type: RollingUpdate
    rollingUpdate: {maxSurge: 25%, maxUnavailable: 0}
  selector:
    matchLabels: {app.kubernetes.io/name: lcplan, app.kubernetes.io/component: server}
  template:
    metadata:
      labels: {app.kubernetes.io/name: lcplan, app.kubernetes.io/component: server}
    spec:
      # SIGTERM: preStop sleep (endpoints drop the pod), then the server drains for
      # --shutdown-grace-ms (10 s); 5 + 10 + slack < 30.
      terminationGracePeriodSeconds: 30
      automountServiceAccountToken: false
      enableServiceLinks: false
      securityContext:
        runAsNonRoot: true
        runAsUser: 10001
        runAsGroup: 10001
        fsGroup: 10001
        seccompProfile: {type: RuntimeDefault}
      topologySpreadConstraints:
        - maxSkew: 1
          topologyKey: kubernetes.io/hostname
          whenUnsatisfiable: ScheduleAnyway
          labelSelector:
            matchLabels: {app.kubernetes.io/name: lcplan, app.kubernetes.io/component: server}
        - maxSkew: 1
          topologyKey: topology.kubernetes.io/zone
          whenUnsatisfiable: ScheduleAnyway
          labelSelector:
            matchLabels: {app.kubernetes.io/name: lcplan, app.kubernetes.io/component: server}
      containers:
        - name: lcplan-server
          # Replaced by the registry-qualified name in kustomization.yaml (images:).
          image: lcplan-server:0.1.0
          # The image's LCPLAN_* defaults listen on 0.0.0.0:50051 (gRPC) and 0.0.0.0:9464
          # (/metrics) and read /opt/lcplan/models and /opt/lcplan/maps; any flag here wins.
          args:
            - --max-inflight=2
            - --max-budget-ms=60000
            - --max-connection-age-ms=30000
            - --max-connection-age-grace-ms=70000
          ports:
            - {name: grpc, containerPort: 50051, protocol: TCP}
            - {name: metrics, containerPort: 9464, protocol: TCP}
          startupProbe:
            grpc: {port: 50051}
            periodSeconds: 2
            failureThreshold: 60
          livenessProbe:
            grpc: {port: 50051}
            periodSeconds: 10
            failureThreshold: 3
          readinessProbe:
            grpc: {port: 50051, service: lcplan.v1.Planner}
            periodSeconds: 5
            failureThreshold: 1
          resources:
            requests: {cpu: "2", memory: 1Gi}
            limits: {memory: 2Gi}
          securityContext:
            allowPrivilegeEscalation: false
            readOnlyRootFilesystem: true
            runAsNonRoot: true
            runAsUser: 10001
            runAsGroup: 10001
            capabilities: {drop: [ALL]}
            seccompProfile: {type: RuntimeDefault}
          lifecycle:
            preStop:
              exec: {command: ["sleep", "5"]}
---
apiVersion: v1
kind: Service
metadata:
  name: lcplan-headless
  labels: {app.kubernetes.io/name: lcplan, app.kubernetes.io/component: server}
spec:
  clusterIP: None
  # Clients balance over every ready pod themselves; the pods' own health gates readiness.
  selector: {app.kubernetes.io/name: lcplan, app.kubernetes.io/component: server}
  ports:
    - {name: grpc, port: 50051, targetPort: grpc, protocol: TCP, appProtocol: grpc}
---
apiVersion: v1
kind: Service
metadata:
  name: lcplan-metrics
  labels:
    app.kubernetes.io/name: lcplan
    app.kubernetes.io/component: server
    app.kubernetes.io/part-of: lcplan-metrics
spec:
  selector: {app.kubernetes.io/name: lcplan, app.kubernetes.io/component: server}
  ports:
    - {name: metrics, port: 9464, targetPort: metrics, protocol: TCP, appProtocol: http}
---
apiVersion: policy/v1
kind: PodDisruptionBudget
metadata:
  name: lcplan
  labels: {app.kubernetes.io/name: lcplan, app.kubernetes.io/component: server}
spec:
  # Voluntary disruptions (drains, upgrades) take one pod at a time; the HPA keeps at least 2.
  maxUnavailable: 1
  selector:
    matchLabels: {app.kubernetes.io/name: lcplan, app.kubernetes.io/component: server}
