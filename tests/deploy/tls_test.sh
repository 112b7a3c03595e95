#!/usr/bin/env bash
# TLS and mutual TLS on the gRPC port, with certificates made here by openssl (a CA, a server
# certificate for 127.0.0.1/localhost, a client certificate, and a second "rogue" CA with its own
# client certificate):
#   - a TLS server refuses a plaintext client, and a client that trusts another CA refuses it,
#     each client hinting at the likely cause (the server speaks TLS: pass --tls-ca; the TLS
#     set-up failed: plaintext server, another CA or a client certificate);
#     a client with --tls-ca of the right CA gets SERVING and a Predict answer;
#   - a mutual-TLS server refuses a TLS client with no certificate and one whose certificate the
#     rogue CA signed, and serves the client whose certificate its CA signed;
#   - the metrics port stays plaintext HTTP; a half-given TLS flag pair is refused, naming it;
#   - certificates rotate without a restart: a server whose files are replaced by a certificate of
#     another CA serves new connections with it within --tls-refresh-s.
# Usage: tls_test.sh BIN_DIR SOURCE_DIR BUILD_MAPS_DIR
set -euo pipefail
# shellcheck source=lib.sh
. "$(dirname "${BASH_SOURCE[0]}")/lib.sh"
setup_server_test "$@"

cd "$WORK"
make_ca ca
make_ca rogue
make_cert server ca "subjectAltName=IP:127.0.0.1,DNS:localhost
extendedKeyUsage=serverAuth"
make_cert client ca "extendedKeyUsage=clientAuth"
make_cert rogue-client rogue "extendedKeyUsage=clientAuth"
make_cert rotated rogue "subjectAltName=IP:127.0.0.1,DNS:localhost
extendedKeyUsage=serverAuth"

MODELS="$(artifact_dir models "$ROOT/models/second_order.lcm")"
MAPS="$(artifact_dir maps "$BUILD_MAPS/Berlin_0_256.lcmap")"
health() {  # ADDR CLIENT-FLAGS...: exit code of `lcplan health`
  local addr=$1
  shift
  "$BIN/lcplan" health --server "$addr" --deadline-ms 10000 "$@" >"$WORK/health.out" 2>&1
}
expect_refused() {  # WHAT HINT ADDR FLAGS...: the "hint: " line must contain HINT
  local what=$1 hint=$2
  shift 2
  if health "$@"; then fail "$what: the call succeeded"; fi
  grep -q 'UNAVAILABLE' "$WORK/health.out" \
    || { cat "$WORK/health.out" >&2; fail "$what: refused, but not with UNAVAILABLE (output above)"; }
  grep -qF -- "$hint" "$WORK/health.out" \
    || { cat "$WORK/health.out" >&2; fail "$what: no hint containing '$hint' (output above)"; }
  echo "ok: $what refused ($(grep -m 1 '^UNAVAILABLE' "$WORK/health.out" | head -c 160)), $(grep -F 'hint:' "$WORK/health.out" | head -c 60)..."
}
# The client's hint after a refusal: a plaintext client is told the server may speak TLS; a TLS
# client whose set-up fails is told what may be wrong.
PLAIN_HINT='hint: the server may speak TLS: pass --tls-ca FILE'
TLS_HINT='hint: the TLS set-up failed: the server may speak plaintext (drop --tls-ca)'


# Half-given flags are refused at start-up, naming them.
if "$BIN/lcplan-server" --listen 127.0.0.1:0 --models "$MODELS" --maps "$MAPS" \
  --tls-cert server.pem >"$WORK/half.log" 2>&1; then
  fail "--tls-cert without --tls-key was accepted"
fi
grep -q -- '--tls-cert and --tls-key go together' "$WORK/half.log" || { cat "$WORK/half.log" >&2; fail "no message naming --tls-key"; }
if "$BIN/lcplan-server" --listen 127.0.0.1:0 --models "$MODELS" --maps "$MAPS" \
  --tls-cert server.pem --tls-key missing.key >"$WORK/missing.log" 2>&1; then
  fail "an unreadable --tls-key was accepted"
fi
grep -q -- '--tls-key missing.key: cannot read' "$WORK/missing.log" || { cat "$WORK/missing.log" >&2; fail "no message naming the missing key file"; }
echo "ok: half-given and unreadable TLS files refused, named"

# TLS.
start_server tls --models "$MODELS" --maps "$MAPS" --tls-cert server.pem --tls-key server.key
TLS_PID=$PID
ADDR="127.0.0.1:$PORT"
grep -q "listening on port $PORT (TLS" "$LOG" || fail "the TLS server does not say it is TLS"
expect_refused "plaintext client of a TLS server" "$PLAIN_HINT" "$ADDR"
expect_refused "client trusting another CA" "$TLS_HINT" "$ADDR" --tls-ca rogue.pem
health "$ADDR" --tls-ca ca.pem || { cat "$WORK/health.out" >&2; fail "TLS client with the right CA refused"; }
# (Outputs are captured first: `producer | grep -q` fails under pipefail when grep exits early.)
out="$("$BIN/lcplan" predict --server "$ADDR" --tls-ca ca.pem --json --model second_order \
  --state 10,10,0,0,0 --waypoint 11,10.5,0.3,0.2,0.2)" || fail "Predict over TLS failed"
grep -q '"duration_s"' <<<"$out" || fail "Predict over TLS answered no duration: $out"
metrics="$(curl -fsS "http://127.0.0.1:$MPORT/metrics")" \
  || fail "metrics are not plaintext HTTP on the TLS server"
grep -q '^lcplan_inflight_plans' <<<"$metrics" || fail "the TLS server's /metrics lacks lcplan_inflight_plans"
echo "ok: TLS server serves a TLS client (health, Predict), metrics over plain HTTP"
stop_server "$TLS_PID"

# Rotation: the server's files are replaced (as a Kubernetes Secret update does) by a
# certificate the rogue CA signed; new connections get it within --tls-refresh-s, no restart.
cp server.pem live.pem
cp server.key live.key
start_server rotate --models "$MODELS" --maps "$MAPS" --tls-cert live.pem --tls-key live.key \
  --tls-refresh-s 1
ROTATE_PID=$PID
ADDR="127.0.0.1:$PORT"
health "$ADDR" --tls-ca ca.pem || { cat "$WORK/health.out" >&2; fail "rotation: the first certificate is not served"; }
cp rotated.key live.key.new && cp rotated.pem live.pem.new
mv live.key.new live.key && mv live.pem.new live.pem
rotated=0
for _ in $(seq 1 30); do  # up to 15 s
  if health "$ADDR" --tls-ca rogue.pem; then rotated=1; break; fi
  sleep 0.5
done
[ "$rotated" = 1 ] || { cat "$WORK/health.out" >&2; fail "rotation: the new certificate is not served within 15 s"; }
expect_refused "rotation: a client trusting only the old CA" "$TLS_HINT" "$ADDR" \
  --tls-ca ca.pem
kill -0 "$ROTATE_PID" || fail "rotation: the server is gone"
echo "ok: replaced certificate files serve new connections without a restart"
stop_server "$ROTATE_PID"

# Mutual TLS.
start_server mtls --models "$MODELS" --maps "$MAPS" --tls-cert server.pem --tls-key server.key \
  --tls-client-ca ca.pem
MTLS_PID=$PID
ADDR="127.0.0.1:$PORT"
grep -q "listening on port $PORT (mutual TLS" "$LOG" || fail "the mTLS server does not say it is mutual TLS"
expect_refused "plaintext client of an mTLS server" "$PLAIN_HINT" "$ADDR"
expect_refused "TLS client without a certificate" "$TLS_HINT" "$ADDR" --tls-ca ca.pem
expect_refused "client certificate of another CA" "$TLS_HINT" "$ADDR" --tls-ca ca.pem \
  --tls-cert rogue-client.pem --tls-key rogue-client.key
health "$ADDR" --tls-ca ca.pem --tls-cert client.pem --tls-key client.key \
  || { cat "$WORK/health.out" >&2; fail "mTLS client with the right certificate refused"; }
echo "ok: mTLS server serves only a client whose certificate its CA signed"
stop_server "$MTLS_PID"

# A TLS client of a plaintext server: the set-up hint; a plaintext client of a server that is not
# there: no hint (nothing suggests TLS).
start_server plain --models "$MODELS" --maps "$MAPS"
PLAIN_PID=$PID
expect_refused "TLS client of a plaintext server" "$TLS_HINT" "127.0.0.1:$PORT" --tls-ca ca.pem
stop_server "$PLAIN_PID"
if health "127.0.0.1:$PORT"; then fail "a stopped server answered"; fi
if grep -q 'hint:' "$WORK/health.out"; then cat "$WORK/health.out" >&2; fail "a hint for a closed port"; fi
echo "ok: no hint for a closed port ($(head -c 120 "$WORK/health.out"))"

# The client refuses half-given flags before dialling.
if "$BIN/lcplan" health --server "$ADDR" --tls-cert client.pem >"$WORK/c.out" 2>&1; then
  fail "client --tls-cert without --tls-ca accepted"
fi
grep -q -- '--tls-ca' "$WORK/c.out" || fail "client error does not name --tls-ca"
echo "tls_test: all passed"
