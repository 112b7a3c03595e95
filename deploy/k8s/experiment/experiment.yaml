# The experiment Job and its results volume (see kustomization.yaml). paper.yaml is about 21,600
# runs of a 60 s budget: 360 plan-hours, so --inflight 16 finishes in about a day once the
# HorizontalPodAutoscaler (deploy/k8s/hpa.yaml: 1.5 busy slots a pod) has grown the fleet to
# about 11 pods; a call that finds every slot busy is retried with backoff on another replica.
apiVersion: v1
kind: PersistentVolumeClaim
metadata:
  name: lcplan-experiment
  labels: {app.kubernetes.io/name: lcplan, app.kubernetes.io/component: experiment}
spec:
  accessModes: [ReadWriteOnce]
  resources:
    # runs.jsonl holds each run's request, statistics and cost trace (a few kB a run).
    requests: {storage: 2Gi}
---
apiVersion: batch/v1
kind: Job
metadata:
  name: lcplan-experiment
  labels: {app.kubernetes.io/name: lcplan, app.kubernetes.io/component: experiment}
spec:
  # Every retry resumes from /results/paper/runs.jsonl; a run that keeps failing shows in the
  # pod's log (kubectl logs job/lcplan-experiment -c run).
  backoffLimit: 20
  template:
    metadata:
      labels: {app.kubernetes.io/name: lcplan, app.kubernetes.io/component: experiment}
    spec:
      restartPolicy: OnFailure
      automountServiceAccountToken: false
      enableServiceLinks: false
      securityContext:
        runAsNonRoot: true
        runAsUser: 10001
        runAsGroup: 10001
        fsGroup: 10001
        seccompProfile: {type: RuntimeDefault}
      initContainers:
        # Step 1: every run of the config, resumed from what the volume already holds; a progress
        # line (done, ETA) every 10 s on stderr (kubectl logs job/lcplan-experiment -c run).
        - name: run
          image: lcplan-server:0.1.0
          workingDir: /opt/lcplan/experiments
          command: [/usr/bin/tini, --, /opt/lcplan/bin/lcplan]
          args:
            - experiment
            - run
            - --server=dns:///lcplan-headless.$(POD_NAMESPACE).svc.cluster.local:50051
            - --config=paper.yaml
            - --out=/results/paper
            - --inflight=16
          env:
            - name: POD_NAMESPACE
              valueFrom: {fieldRef: {fieldPath: metadata.namespace}}
          volumeMounts:
            - {name: results, mountPath: /results}
            - {name: tmp, mountPath: /tmp}
          resources:
            requests: {cpu: 250m, memory: 256Mi}
            limits: {memory: 1Gi}
          securityContext: &restricted
            allowPrivilegeEscalation: false
            readOnlyRootFilesystem: true
            runAsNonRoot: true
            runAsUser: 10001
            runAsGroup: 10001
            capabilities: {drop: [ALL]}
            seccompProfile: {type: RuntimeDefault}
      containers:
        # Step 2: results.md and the curve data next to the runs. The image has no Python, so the
        # figures are made where the results are copied to (README, Deploy: the experiment).
        - name: report
          image: lcplan-server:0.1.0
          workingDir: /opt/lcplan/experiments
          command: [/usr/bin/tini, --, /opt/lcplan/bin/lcplan]
          args: [experiment, report, --in=/results/paper, --map-dir=data/maps, --no-figures]
          volumeMounts:
            - {name: results, mountPath: /results}
            - {name: tmp, mountPath: /tmp}
          resources:
            requests: {cpu: 250m, memory: 256Mi}
            limits: {memory: 1Gi}
          securityContext: *restricted
      volumes:
        - name: results
          persistentVolumeClaim: {claimName: lcplan-experiment}
        - name: tmp
          emptyDir: {sizeLimit: 64Mi}
