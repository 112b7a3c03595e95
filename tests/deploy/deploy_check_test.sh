#!/usr/bin/env bash
# Offline checks of every deployment file, and proof that they bite: a broken copy of each file
# must fail its check with an error naming what is broken.
#   deploy_check_test.sh SOURCE_DIR manifests   deploy/check/check.mjs on deploy/k8s/*.yaml,
#                                               deploy/compose.yaml, deploy/service-config.json;
#                                               README.md names the kustomization's image
#   deploy_check_test.sh SOURCE_DIR prometheus  promtool check config deploy/prometheus.yml
#   deploy_check_test.sh SOURCE_DIR broken      each broken copy below is refused
set -euo pipefail
ROOT=$1
MODE=$2
CHECK=(node "$ROOT/deploy/check/check.mjs")
WORK="$(mktemp -d)"
trap 'rm -rf "$WORK"' EXIT

fail() {
  echo "FAIL: $*" >&2
  exit 1
}
[ -d "$ROOT/deploy/check/node_modules" ] \
  || fail "deploy/check/node_modules is missing: run deploy/install-deps.sh (npm ci in deploy/check)"

# broken FILE SED-EXPRESSION EXPECTED-MESSAGE: a copy of deploy/ with FILE changed by the sed
# expression must fail its check, and the output must contain EXPECTED-MESSAGE.
broken() {
  local file=$1 expr=$2 want=$3
  rm -rf "$WORK/deploy"
  cp -r "$ROOT/deploy" "$WORK/deploy"
  rm -rf "$WORK/deploy/check"
  local copy="$WORK/deploy/$file"
  sed -i "$expr" "$copy"
  cmp -s "$ROOT/deploy/$file" "$copy" && fail "the sed expression '$expr' did not change $file"
  local target=$copy out=0
  case "$file" in
    k8s/lcplan.yaml | k8s/hpa.yaml) target="$WORK/deploy/k8s/kustomization.yaml $copy" ;;
    # Rendered where they are used: an overlay's patches by the overlay, the experiment
    # component by the overlay that includes it.
    overlays/*/*) target="$WORK/deploy/$(dirname "$file")/kustomization.yaml" ;;
    k8s/experiment/*) target="$WORK/deploy/overlays/paper/kustomization.yaml $copy" ;;
  esac
  if [ "$file" = prometheus.yml ]; then
    promtool check config "$copy" >"$WORK/out" 2>&1 || out=$?
  else
    # shellcheck disable=SC2086
    "${CHECK[@]}" $target >"$WORK/out" 2>&1 || out=$?
  fi
  [ "$out" -ne 0 ] || { cat "$WORK/out" >&2; fail "broken $file ($expr) passed its check"; }
  grep -qF -- "$want" "$WORK/out" || { cat "$WORK/out" >&2; fail "broken $file ($expr): no error containing '$want'"; }
  echo "ok: broken $file refused: $(grep -F -- "$want" "$WORK/out" | head -n 1 | sed "s#$WORK/##")"
}

# readme_image KUSTOMIZATION README: the image the kustomization points at (newName:newTag) is
# the one README's `kustomize edit set image` and `docker tag`/`docker push` lines name, so that
# following the README changes nothing; prints what differs otherwise and fails.
readme_image() {
  local name tag want line bad=0
  name="$(sed -n 's/^ *newName: *//p' "$1")"
  tag="$(sed -n 's/^ *newTag: *//p' "$1")"
  want="$name:$tag"
  [ -n "$name" ] && [ -n "$tag" ] || { echo "$1: no newName/newTag" >&2; return 1; }
  grep -qF "kustomize edit set image lcplan-server=$want" "$2" \
    || { echo "README: kustomize edit set image names not the kustomization's $want" >&2; bad=1; }
  while IFS= read -r line; do
    grep -qF "$want" <<<"$line" || { echo "README: '$line' names not the kustomization's $want" >&2; bad=1; }
  done < <(grep -E '^docker (tag|push) ' "$2")
  return "$bad"
}

case "$MODE" in
  manifests)
    "${CHECK[@]}" "$ROOT"/deploy/k8s/*.yaml "$ROOT/deploy/compose.yaml" "$ROOT/deploy/service-config.json" \
      "$ROOT"/deploy/k8s/experiment/*.yaml "$ROOT"/deploy/overlays/*/kustomization.yaml
    readme_image "$ROOT/deploy/k8s/kustomization.yaml" "$ROOT/README.md" \
      || fail "README.md and deploy/k8s/kustomization.yaml name different images"
    echo "ok: README.md names the kustomization's image"
    ;;
  prometheus)
    promtool check config "$ROOT/deploy/prometheus.yml"
    ;;
  broken)
    broken k8s/lcplan.yaml 's/readOnlyRootFilesystem: true/readOnlyRootFilesytem: true/' \
      'securityContext/readOnlyRootFilesytem: unknown field'
    broken k8s/lcplan.yaml 's/allowPrivilegeEscalation: false/allowPrivilegeEscalation: true/' \
      'allowPrivilegeEscalation: must be false'
    broken k8s/lcplan.yaml 's/capabilities: {drop: \[ALL\]}/capabilities: {drop: [NET_RAW]}/' \
      'capabilities/drop: must include ALL'
    broken k8s/lcplan.yaml 's/containerPort: 50051/containerPort: "50051"/' \
      'ports/0/containerPort type'
    broken k8s/lcplan.yaml 's/^  maxUnavailable: 1/  maxUnavailabe: 1/' \
      '/spec/maxUnavailabe: unknown field'
    broken k8s/lcplan.yaml 's/^  revisionHistoryLimit: 5/  replicas: 2\n  revisionHistoryLimit: 5/' \
      'sets spec.replicas, but the HPA'
    broken k8s/lcplan.yaml 's/clusterIP: None/clusterIp: None/' '/spec/clusterIp: unknown field'
    broken k8s/hpa.yaml 's/minReplicas: 2/minReplicas: two/' '/spec/minReplicas type'
    broken k8s/hpa.yaml 's/type: AverageValue, averageValue/type: AverageValue, averageVal/' \
      'target/averageVal: unknown field'
    broken k8s/servicemonitor.yaml 's/interval: 5s/intervall: 5s/' \
      'endpoints/0/intervall: unknown field'
    broken k8s/prometheus-adapter.yaml 's/metricsQuery:/metricQuery:/' \
      "required property 'metricsQuery'"
    broken k8s/kustomization.yaml 's/- hpa.yaml/- hpa.yml/' 'hpa.yml does not exist'
    broken k8s/kustomization.yaml 's#newName: registry.example.com/robotics/lcplan-server#newName: lcplan-server#' \
      'is not registry-qualified'
    broken k8s/kustomization.yaml 's/^  - name: lcplan-server/  - name: lcplan-srv/' \
      'lcplan-srv is no container image of the resources'
    # The TLS overlays: exec probes over TLS with the server's files, every file mounted.
    broken overlays/tls/tls-patch.yaml \
      's#--tls-ca, /etc/lcplan/tls/ca.crt, --deadline-ms, "1500"\]$#--deadline-ms, "1500"]#' \
      'no --tls-ca (the probe would dial plaintext)'
    broken overlays/tls/tls-patch.yaml 's/op: replace/op: rplace/' "unknown op 'rplace'"
    broken overlays/tls/tls-patch.yaml 's#mountPath: /etc/lcplan/tls,#mountPath: /etc/lcplan/certs,#' \
      '/etc/lcplan/tls/tls.crt is under no volumeMount'
    broken overlays/tls/tls-patch.yaml 's#path: /spec/template/spec/containers/0/livenessProbe#path: /spec/template/spec/containers/0/livenesProbe#' \
      'livenessProbe/grpc: the native gRPC probe speaks plaintext only'
    broken overlays/mtls/mtls-patch.yaml \
      's#value: /etc/lcplan/probe-tls/tls\.\(crt\|key\)$#value: "1500"#; s#value: --tls-\(cert\|key\)$#value: --deadline-ms#' \
      'the server wants client certificates (--tls-client-ca): pass --tls-cert and --tls-key'
    # The experiment Job: a Job's restart policy, the headless Service, results on the claim.
    broken k8s/experiment/experiment.yaml 's/restartPolicy: OnFailure/restartPolicy: Always/' \
      "(a Job's pods: OnFailure or Never)"
    broken k8s/experiment/experiment.yaml 's#dns:///lcplan-headless\.#dns:///lcplan-metrics.#' \
      'Service lcplan-metrics is not headless'
    broken k8s/experiment/experiment.yaml 's#--out=/results/paper#--out=/tmp/paper#' \
      '--out /tmp/paper is on no PersistentVolumeClaim volume'
    broken k8s/experiment/experiment.yaml 's/backoffLimit: 20/backoffLimt: 20/' \
      '/spec/backoffLimt: unknown field'
    broken k8s/experiment/experiment.yaml 's/claimName: lcplan-experiment/claimName: lcplan-results/' \
      'PersistentVolumeClaim lcplan-results is in no resource'
    broken overlays/paper/kustomization.yaml 's/newTag: 0.1.0/newTag: 0.2.0/' \
      "the rendered containers run different images"
    broken compose.yaml 's/read_only: true/read_onlyy: true/' '"additionalProperty":"read_onlyy"'
    broken compose.yaml 's/stop_grace_period: 30s/stop_grace_period: 30/' 'stop_grace_period must be string'
    broken service-config.json 's/"UNAVAILABLE"/"UNAVAILABEL"/' 'retryableStatusCodes/0 must be equal to one of the allowed values'
    broken service-config.json 's/"maxBackoff"/"maxBackof"/' '"additionalProperty":"maxBackof"'
    broken prometheus.yml 's/scrape_interval: 5s/scrape_intervall: 5s/' 'scrape_intervall not found'
    broken prometheus.yml 's/- job_name: lcplan/- job_name: ""/' 'job_name is empty'
    # The README check bites: a kustomization pointing elsewhere than the README is refused.
    sed 's#newName: registry.example.com/robotics/#newName: registry.example.com/lcplan/#' \
      "$ROOT/deploy/k8s/kustomization.yaml" >"$WORK/kustomization.yaml"
    if readme_image "$WORK/kustomization.yaml" "$ROOT/README.md" 2>"$WORK/out"; then
      fail "a kustomization image other than the README's passed"
    fi
    grep -qF 'names not the kustomization' "$WORK/out" || { cat "$WORK/out" >&2; fail "no error naming the image"; }
    echo "ok: broken kustomization image refused: $(head -n 1 "$WORK/out")"
    echo "deploy_check_test broken: every broken copy refused"
    ;;
  *)
    fail "unknown mode $MODE (manifests, prometheus or broken)"
    ;;
esac
