# JSON 6902 patch of the base Deployment (tls/kustomization.yaml): the Secret as a read-only
# volume, the server's --tls-* flags, and exec probes running `lcplan health` over TLS.
# Liveness asks the "" service (the process answers), startup and readiness ask
# lcplan.v1.Planner (SERVING once every artifact has loaded), as the base's gRPC probes do.
- op: add
  path: /spec/template/spec/volumes
  value:
    - name: tls
      secret: {secretName: lcplan-tls, defaultMode: 288}  # = 0440 (decimal: YAML 1.1 and 1.2 read 0440 differently)
- op: add
  path: /spec/template/spec/containers/0/volumeMounts
  value:
    - {name: tls, mountPath: /etc/lcplan/tls, readOnly: true}
- op: add
  path: /spec/template/spec/containers/0/args/-
  value: --tls-cert=/etc/lcplan/tls/tls.crt
- op: add
  path: /spec/template/spec/containers/0/args/-
  value: --tls-key=/etc/lcplan/tls/tls.key
- op: replace
  path: /spec/template/spec/containers/0/startupProbe
  value:
    exec:
      command: [/opt/lcplan/bin/lcplan, health, --server, "localhost:50051",
                --tls-ca, /etc/lcplan/tls/ca.crt, --deadline-ms, "1500"]
    periodSeconds: 2
    timeoutSeconds: 2
    failureThreshold: 60
- op: replace
  path: /spec/template/spec/containers/0/livenessProbe
  value:
    exec:
      command: [/opt/lcplan/bin/lcplan, health, --server, "localhost:50051", --service, "",
                --tls-ca, /etc/lcplan/tls/ca.crt, --deadline-ms, "1500"]
    periodSeconds: 10
    timeoutSeconds: 2
    failureThreshold: 3
- op: replace
  path: /spec/template/spec/containers/0/readinessProbe
  value:
    exec:
      command: [/opt/lcplan/bin/lcplan, health, --server, "localhost:50051",
                --tls-ca, /etc/lcplan/tls/ca.crt, --deadline-ms, "1500"]
    periodSeconds: 5
    timeoutSeconds: 2
    failureThreshold: 1
