# JSON 6902 patch of the TLS overlay's Deployment (mtls/kustomization.yaml): the client-CA flag,
# the probes' client certificate as a second read-only Secret volume, and the probes presenting it.
- op: add
  path: /spec/template/spec/volumes/-
  value:
    name: probe-tls
    secret: {secretName: lcplan-probe-tls, defaultMode: 288}  # = 0440 (decimal: YAML 1.1 and 1.2 read 0440 differently)
- op: add
  path: /spec/template/spec/containers/0/volumeMounts/-
  value: {name: probe-tls, mountPath: /etc/lcplan/probe-tls, readOnly: true}
- op: add
  path: /spec/template/spec/containers/0/args/-
  value: --tls-client-ca=/etc/lcplan/tls/ca.crt
- op: add
  path: /spec/template/spec/containers/0/startupProbe/exec/command/-
  value: --tls-cert
- op: add
  path: /spec/template/spec/containers/0/startupProbe/exec/command/-
  value: /etc/lcplan/probe-tls/tls.crt
- op: add
  path: /spec/template/spec/containers/0/startupProbe/exec/command/-
  value: --tls-key
- op: add
  path: /spec/template/spec/containers/0/startupProbe/exec/command/-
  value: /etc/lcplan/probe-tls/tls.key
- op: add
  path: /spec/template/spec/containers/0/livenessProbe/exec/command/-
  value: --tls-cert
- op: add
  path: /spec/template/spec/containers/0/livenessProbe/exec/command/-
  value: /etc/lcplan/probe-tls/tls.crt
- op: add
  path: /spec/template/spec/containers/0/livenessProbe/exec/command/-
  value: --tls-key
- op: add
  path: /spec/template/spec/containers/0/livenessProbe/exec/command/-
  value: /etc/lcplan/probe-tls/tls.key
- op: add
  path: /spec/template/spec/containers/0/readinessProbe/exec/command/-
  value: --tls-cert
- op: add
  path: /spec/template/spec/containers/0/readinessProbe/exec/command/-
  value: /etc/lcplan/probe-tls/tls.crt
- op: add
  path: /spec/template/spec/containers/0/readinessProbe/exec/command/-
  value: --tls-key
- op: add
  path: /spec/template/spec/containers/0/readinessProbe/exec/command/-
  value: /etc/lcplan/probe-tls/tls.key
