# Keeps /metrics (9464, plaintext HTTP) cluster-internal, as the README promises: only pods of
# this cluster (any namespace: Prometheus usually runs in its own) reach it, never an address
# outside the cluster. gRPC (50051) stays open to clients inside the cluster; put a gateway or a
# LoadBalancer Service (with --tls-*) in front for clients outside. Needs a CNI that enforces
# NetworkPolicy (Calico, Cilium, ...); without one it is accepted and does nothing.
apiVersion: networking.k8s.io/v1
kind: NetworkPolicy
metadata:
  name: lcplan
  labels: {app.kubernetes.io/name: lcplan, app.kubernetes.io/component: server}
spec:
  podSelector:
    matchLabels: {app.kubernetes.io/name: lcplan, app.kubernetes.io/component: server}
  policyTypes:
    - Ingress
  ingress:
    - from:
        - namespaceSelector: {}
      ports:
        - protocol: TCP
          port: 50051
        - protocol: TCP
          port: 9464
