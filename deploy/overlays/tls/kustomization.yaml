# TLS on the gRPC port: kubectl apply -k deploy/overlays/tls   (mutual TLS: deploy/overlays/mtls)
# The base (deploy/k8s) with the server's certificate mounted from the Secret lcplan-tls and the
# native gRPC probes (plaintext only) replaced by exec probes that run the image's own client,
# `lcplan health`, over TLS with the same files. The Secret holds, under these keys:
#   tls.crt  the server's certificate chain (PEM), for DNS names `localhost` (the probes dial
#            localhost:50051 inside the pod) and the headless Service's names
#            (lcplan-headless.NAMESPACE.svc.cluster.local, ...; what clients dial)
#   tls.key  its private key (PEM)
#   ca.crt   the CA that signed it (PEM; clients pass it as --tls-ca)
# cert-manager's Certificate writes exactly these keys; by hand:
#   kubectl create secret generic lcplan-tls --from-file=tls.crt=server.pem \
#       --from-file=tls.key=server.key --from-file=ca.crt=ca.pem
# The server re-reads the files every --tls-refresh-s (60 s), so a renewed Secret is picked up
# without a restart. /metrics stays plaintext (deploy/k8s/networkpolicy.yaml keeps it inside).
apiVersion: kustomize.config.k8s.io/v1beta1
kind: Kustomization
resources:
  - ../../k8s
patches:
  - path: tls-patch.yaml
    target: {kind: Deployment, name: lcplan}
