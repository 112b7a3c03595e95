#!/usr/bin/env bash
# The TLS overlays' probes work: deploy/overlays/tls and deploy/overlays/mtls are rendered
# (deploy/check/check.mjs --render), and a real server is started with the Deployment's own
# --tls-* flags and each probe's exec command is run as the kubelet would run it. Paths are
# mapped to this machine: /etc/lcplan/tls and /etc/lcplan/probe-tls to certificates made here
# with openssl (server certificate for localhost, as the overlay asks; probe client certificate
# from the same CA), /opt/lcplan/bin to BIN_DIR, and the port to the server's (127.0.0.1, picked
# by the kernel). Every probe must pass against its overlay's server, and the mTLS readiness probe
# without its client certificate must fail (the server really wants one).
# Usage: k8s_tls_probes_test.sh BIN_DIR SOURCE_DIR BUILD_MAPS_DIR
set -euo pipefail
# shellcheck source=lib.sh
. "$(dirname "${BASH_SOURCE[0]}")/lib.sh"
setup_server_test "$@"
[ -d "$ROOT/deploy/check/node_modules" ] \
  || fail "deploy/check/node_modules is missing: run deploy/install-deps.sh (npm ci in deploy/check)"

cd "$WORK"
mkdir -p tls probe-tls
make_ca ca
make_cert lcplan ca "subjectAltName=DNS:localhost,DNS:lcplan-headless
extendedKeyUsage=serverAuth"
make_cert probe ca "extendedKeyUsage=clientAuth"
# Laid out as the Secrets mount them (tls.crt, tls.key, ca.crt).
cp ca.pem tls/ca.crt
cp lcplan.pem tls/tls.crt
cp lcplan.key tls/tls.key
cp probe.pem probe-tls/tls.crt
cp probe.key probe-tls/tls.key
MODELS="$(artifact_dir models "$ROOT/models/second_order.lcm")"
MAPS="$(artifact_dir maps "$BUILD_MAPS/Berlin_0_256.lcmap")"

# rendered OVERLAY: prints the lcplan-server container's args (one line "args ARG...") and each
# probe's command ("startupProbe ARG..."), the fields separated by US (0x1f: an empty argument,
# --service "", stays a field).
rendered() {
  node "$ROOT/deploy/check/check.mjs" --render "$ROOT/deploy/overlays/$1" >"$WORK/$1.yaml"
  node --input-type=module -e '
    import fs from "node:fs";
    import { createRequire } from "node:module";
    const YAML = createRequire(process.argv[1])("yaml");
    const d = YAML.parseAllDocuments(fs.readFileSync(process.argv[2], "utf8")).map((x) => x.toJS())
      .find((x) => x?.kind === "Deployment");
    const c = d.spec.template.spec.containers.find((x) => x.name === "lcplan-server");
    console.log(["args", ...c.args].join("\x1f"));
    for (const p of ["startupProbe", "livenessProbe", "readinessProbe"])
      console.log([p, ...c[p].exec.command].join("\x1f"));
  ' "$ROOT/deploy/check/package.json" "$WORK/$1.yaml"
}

map_path() {  # ARG: the argument with the pod's paths and port replaced by this machine's
  local a=$1
  a="${a//\/etc\/lcplan\/probe-tls/$WORK/probe-tls}"
  a="${a//\/etc\/lcplan\/tls/$WORK/tls}"
  a="${a//\/opt\/lcplan\/bin/$BIN}"
  echo "${a//localhost:50051/localhost:${PORT:-50051}}"
}

for overlay in tls mtls; do
  server_args=()
  declare -A probes=()
  while IFS=$'\x1f' read -r -a fields; do
    if [ "${fields[0]}" = args ]; then
      for a in "${fields[@]:1}"; do
        case "$a" in --tls-*) server_args+=("$(map_path "$a")") ;; esac
      done
    else
      probes[${fields[0]}]="$(printf '%s\x1f' "${fields[@]:1}")"
    fi
  done < <(rendered "$overlay")
  [ ${#server_args[@]} -ge 2 ] || fail "$overlay: the rendered Deployment has no --tls-* flags"
  [ ${#probes[@]} -eq 3 ] || fail "$overlay: want 3 exec probes, got ${#probes[@]}"
  start_server "$overlay" --models "$MODELS" --maps "$MAPS" "${server_args[@]}"
  grep -Eq "listening on port $PORT \((TLS|mutual TLS)" "$LOG" || { cat "$LOG" >&2; fail "$overlay: the server is not TLS"; }
  for name in startupProbe livenessProbe readinessProbe; do
    IFS=$'\x1f' read -r -a cmd <<<"${probes[$name]}"
    mapped=()
    for a in "${cmd[@]}"; do mapped+=("$(map_path "$a")"); done
    # The startup probe is retried by the kubelet until SERVING; here the server is asked until
    # it is (the same files), then every probe must pass at its first try.
    if [ "$name" = startupProbe ]; then
      "${mapped[@]}" --wait-ms 120000 >/dev/null 2>&1 || true
    fi
    "${mapped[@]}" >"$WORK/probe.out" 2>&1 \
      || { cat "$WORK/probe.out" "$LOG" >&2; fail "$overlay: $name failed: ${cmd[*]}"; }
    echo "ok: $overlay $name passes: $(head -c 80 "$WORK/probe.out")"
  done
  if [ "$overlay" = mtls ]; then
    IFS=$'\x1f' read -r -a cmd <<<"${probes[readinessProbe]}"
    plain=()
    skip=0
    for a in "${cmd[@]}"; do
      if [ "$skip" -eq 1 ]; then skip=0; continue; fi
      case "$a" in --tls-cert | --tls-key) skip=1; continue ;; esac
      plain+=("$(map_path "$a")")
    done
    if "${plain[@]}" >"$WORK/probe.out" 2>&1; then
      fail "mtls: the readiness probe without a client certificate passed: the server does not want one"
    fi
    echo "ok: mtls readiness probe without its client certificate refused"
  fi
  kill -TERM "$PID"
  wait "$PID" || true
  unset probes
done
echo "k8s_tls_probes_test: every probe of the TLS overlays passes against a server with the overlay's flags"
