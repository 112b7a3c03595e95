# Mutual TLS on the gRPC port: kubectl apply -k deploy/overlays/mtls
# The TLS overlay (deploy/overlays/tls, whose Secret lcplan-tls it uses) plus --tls-client-ca: only
# clients with a certificate signed by the Secret's ca.crt get in, the probes too, so the probes
# present a client certificate from a second Secret, lcplan-probe-tls (tls.crt, tls.key; signed
# by the same CA). Clients pass --tls-ca, --tls-cert and --tls-key.
apiVersion: kustomize.config.k8s.io/v1beta1
kind: Kustomization
resources:
  - ../tls
patches:
  - path: mtls-patch.yaml
    target: {kind: Deployment, name: lcplan}
