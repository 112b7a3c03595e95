# The Prometheus Adapter rule that serves lcplan_inflight_plans to the HPA (hpa.yaml) as a pods
# custom metric: the 1-minute average of each pod's busy plan slots. Apply it in the adapter's
# namespace as its config (or copy `rules` into the adapter Helm chart's `rules.custom`), not with
# the lcplan kustomization. Prometheus must label the series with namespace and pod, as the
# ServiceMonitor (servicemonitor.yaml) or kubernetes_sd relabelling do.
apiVersion: v1
kind: ConfigMap
metadata:
  name: adapter-config
  labels: {app.kubernetes.io/name: prometheus-adapter}
data:
  config.yaml: |
    rules:
      - seriesQuery: 'lcplan_inflight_plans{namespace!="",pod!=""}'
        resources:
          overrides:
            namespace: {resource: namespace}
            pod: {resource: pod}
        name:
          matches: "^lcplan_inflight_plans$"
          as: "lcplan_inflight_plans"
        metricsQuery: 'sum(avg_over_time(<<.Series>>{<<.LabelMatchers>>}[1m])) by (<<.GroupBy>>)'
