# The service and the paper's experiment Job together: kubectl apply -k deploy/overlays/paper
# (the base deploy/k8s plus the Component deploy/k8s/experiment; see its kustomization.yaml).
apiVersion: kustomize.config.k8s.io/v1beta1
kind: Kustomization
resources:
  - ../../k8s
components:
  - ../../k8s/experiment
# The Job runs the Deployment's image (its client); the base's images: applies to the base's
# resources only, so the same line is here (`kustomize edit set image` in both directories).
images:
  - name: lcplan-server
    newName: registry.example.com/robotics/lcplan-server
    newTag: 0.1.0
