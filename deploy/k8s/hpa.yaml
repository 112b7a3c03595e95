# Scales on what saturates lcplan-server: busy plan slots. Each pod has --max-inflight 2 slots and
# no queue, so the target is 1.5 busy slots per pod on average (75 %), leaving headroom while a
# new pod starts. lcplan_inflight_plans reaches the HPA through the Prometheus Adapter
# (prometheus-adapter.yaml has its rule). CPU is the fallback: while the custom metric is
# unavailable (no adapter, Prometheus down) the HPA still scales up on CPU, but it does not scale
# down until every metric answers again (HPA semantics).
apiVersion: autoscaling/v2
kind: HorizontalPodAutoscaler
metadata:
  name: lcplan
  labels: {app.kubernetes.io/name: lcplan, app.kubernetes.io/component: server}
spec:
  scaleTargetRef: {apiVersion: apps/v1, kind: Deployment, name: lcplan}
  minReplicas: 2
  maxReplicas: 16
  metrics:
    - type: Pods
      pods:
        metric: {name: lcplan_inflight_plans}
        target: {type: AverageValue, averageValue: 1500m}
    - type: Resource
      resource:
        name: cpu
        target: {type: Utilization, averageUtilization: 80}
  behavior:
    scaleUp:
      # Refused plans are lost work: add capacity at once, doubling or +4 pods per 15 s.
      stabilizationWindowSeconds: 0
      selectPolicy: Max
      policies:
        - {type: Percent, value: 100, periodSeconds: 15}
        - {type: Pods, value: 4, periodSeconds: 15}
    scaleDown:
      stabilizationWindowSeconds: 300
      policies:
        - {type: Pods, value: 1, periodSeconds: 60}
