# The paper's experiment protocol as a Kubernetes Job, a kustomize Component: include it in an
# overlay next to the Deployment (deploy/overlays/paper does: kubectl apply -k deploy/overlays/paper).
#   experiment.yaml  a PersistentVolumeClaim for the results and a Job whose first step (init
#                    container `run`) runs `lcplan experiment run` against the headless Service
#                    (dns:///lcplan-headless.NAMESPACE.svc.cluster.local:50051, round_robin over
#                    the ready replicas) into /results/paper, and whose second step (container
#                    `report`) writes the report next to the runs.
# Resumable: the runs are keyed, and a run already in /results/paper/runs.jsonl is not made
# again, so a pod that dies (node drain, OOM) is replaced by the Job and goes on where it
# stopped, and re-running the Job (kubectl delete job lcplan-experiment, apply again) resumes.
# The config, the problems and the .map files the trajectory check reads are in the image
# (/opt/lcplan/experiments, from bench/experiments and data/maps).
apiVersion: kustomize.config.k8s.io/v1alpha1
kind: Component
resources:
  - experiment.yaml
