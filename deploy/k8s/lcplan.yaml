# lcplan-server on Kubernetes: a Deployment with native gRPC probes, a headless Service for
# client-side round_robin (clients dial dns:///lcplan-headless.<namespace>.svc.cluster.local:50051),
# a ClusterIP Service for metrics scraping, and a CPU-based HorizontalPodAutoscaler.
# Each plan is CPU-bound for its whole budget, so a replica gets 2 CPUs and --max-inflight 2;
# extra plans are refused with RESOURCE_EXHAUSTED and clients retry on another replica.
apiVersion: apps/v1
kind: Deployment
metadata:
  name: lcplan
  labels: {app: lcplan}
spec:
  replicas: 2
  selector:
    matchLabels: {app: lcplan}
  template:
    metadata:
      labels: {app: lcplan}
      annotations:
        prometheus.io/scrape: "true"
        prometheus.io/port: "9464"
    spec:
      terminationGracePeriodSeconds: 30
      containers:
        - name: lcplan-server
          image: lcplan-server:0.1.0
          args: ["--max-inflight=2", "--max-budget-ms=60000"]
          ports:
            - {name: grpc, containerPort: 50051}
            - {name: metrics, containerPort: 9464}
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
          resources:
            requests: {cpu: "2", memory: 1Gi}
            limits: {memory: 2Gi}
          lifecycle:
            preStop:
              exec: {command: ["sleep", "5"]}
---
apiVersion: v1
kind: Service
metadata:
  name: lcplan-headless
spec:
  clusterIP: None
  selector: {app: lcplan}
  ports:
    - {name: grpc, port: 50051, targetPort: 50051}
---
apiVersion: v1
kind: Service
metadata:
  name: lcplan-metrics
spec:
  selector: {app: lcplan}
  ports:
    - {name: metrics, port: 9464, targetPort: 9464}
---
apiVersion: autoscaling/v2
kind: HorizontalPodAutoscaler
metadata:
  name: lcplan
spec:
  scaleTargetRef: {apiVersion: apps/v1, kind: Deployment, name: lcplan}
  minReplicas: 2
  maxReplicas: 16
  metrics:
    - type: Resource
      resource:
        name: cpu
        target: {type: Utilization, averageUtilization: 70}
