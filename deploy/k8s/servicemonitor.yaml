# For clusters with the Prometheus Operator: scrape every lcplan pod through the metrics Service
# (selected by its labels). Not in kustomization.yaml's resources, since the ServiceMonitor kind
# exists only where the operator is installed: `kubectl apply -f deploy/k8s/servicemonitor.yaml`.
# Without the operator, annotate-based or static scraping works the same: /metrics on port 9464.
apiVersion: monitoring.coreos.com/v1
kind: ServiceMonitor
metadata:
  name: lcplan
  labels: {app.kubernetes.io/name: lcplan}
spec:
  selector:
    matchLabels: {app.kubernetes.io/name: lcplan, app.kubernetes.io/part-of: lcplan-metrics}
  endpoints:
    - port: metrics
      path: /metrics
      interval: 5s
