# kubectl apply -k deploy/k8s      (Kubernetes >= 1.24: gRPC probes; namespace from the context)
# Point the image at your registry before applying, e.g.
#   kustomize edit set image lcplan-server=registry.example.com/robotics/lcplan-server:0.1.0
# (or edit newName/newTag below). servicemonitor.yaml and prometheus-adapter.yaml are applied
# separately (they need the Prometheus Operator and the Prometheus Adapter).
apiVersion: kustomize.config.k8s.io/v1beta1
kind: Kustomization
resources:
  - lcplan.yaml
  - hpa.yaml
  - networkpolicy.yaml
images:
  - name: lcplan-server
    newName: registry.example.com/robotics/lcplan-server
    newTag: 0.1.0
