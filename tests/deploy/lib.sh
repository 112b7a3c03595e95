# Helpers for the shell tests that start servers (sourced). Every server listens on 127.0.0.1
# only, with a port the kernel picks (read back from its log), and is killed when the test exits.
# A test calls setup_server_test with its arguments first; the helpers use BIN (build/bin), ROOT
# (source tree) and WORK (a scratch directory) that it sets.

# setup_server_test BIN_DIR SOURCE_DIR BUILD_MAPS_DIR: sets BIN, ROOT, BUILD_MAPS and a fresh
# WORK; on exit every server started here is killed and WORK removed.
setup_server_test() {
  BIN="$(cd "$1" && pwd)"
  ROOT="$(cd "$2" && pwd)"
  BUILD_MAPS="$(cd "$3" && pwd)"
  WORK="$(mktemp -d)"
  trap 'stop_all_servers; rm -rf "$WORK"' EXIT
}

fail() {
  echo "FAIL: $*" >&2
  exit 1
}

SERVER_PIDS=()
stop_all_servers() {
  local pid
  for pid in "${SERVER_PIDS[@]}"; do kill -KILL "$pid" 2>/dev/null || true; done
}

# A directory with the given artifacts copied in: artifact_dir NAME FILE...
artifact_dir() {
  local dir="$WORK/$1"
  shift
  mkdir -p "$dir"
  local f
  for f in "$@"; do
    [ -f "$f" ] || fail "missing test artifact $f (make build bundles the maps)"
    cp -f "$f" "$dir/"  # copies: the server refuses links out of its directories
  done
  echo "$dir"
}

# start_server NAME FLAG...: starts lcplan-server with 127.0.0.1:0 ports, waits until its log
# shows the gRPC port (and the metrics port), sets PORT, MPORT, PID and LOG for NAME.
start_server() {
  local name=$1
  shift
  LOG="$WORK/$name.log"
  "$BIN/lcplan-server" --listen 127.0.0.1:0 --metrics-listen 127.0.0.1:0 "$@" >"$LOG" 2>&1 &
  PID=$!
  SERVER_PIDS+=("$PID")
  PORT=""
  MPORT=""
  local _
  for _ in $(seq 1 1200); do
    PORT="$(sed -n 's/.*listening on port \([0-9][0-9]*\).*/\1/p' "$LOG" | head -n 1)"
    MPORT="$(sed -n 's/.*metrics on port \([0-9][0-9]*\).*/\1/p' "$LOG" | head -n 1)"
    [ -n "$PORT" ] && [ -n "$MPORT" ] && return 0
    kill -0 "$PID" 2>/dev/null || { cat "$LOG" >&2; fail "lcplan-server $name exited at start-up"; }
    sleep 0.1
  done
  cat "$LOG" >&2
  fail "lcplan-server $name did not become SERVING in 120 s"
}

# stop_server PID: SIGTERM, and the exit code must be 0.
stop_server() {
  kill -TERM "$1"
  local code=0
  wait "$1" || code=$?
  [ "$code" -eq 0 ] || fail "lcplan-server (pid $1) exited with $code after SIGTERM"
}

# metric PORT REGEX: the value of the first /metrics sample line matching REGEX (0 if none).
# The whole scrape is read before matching, so no reader exits early (pipefail-safe).
metric() {
  local text
  text="$(curl -fsS "http://127.0.0.1:$1/metrics")" || { echo 0; return 0; }
  awk -v re="^$2 " '$0 ~ re && !done {printf "%d\n", $NF; done = 1} END {if (!done) print 0}' \
    <<<"$text"
}

# Test certificates in the current directory: make_ca NAME writes NAME.key and NAME.pem (a
# self-signed CA); make_cert NAME CA EXT writes NAME.key and NAME.pem signed by CA, with the
# openssl extensions EXT (one per line).
make_ca() {  # NAME
  openssl req -x509 -newkey rsa:2048 -nodes -days 2 -subj "/CN=$1 test CA" \
    -keyout "$1.key" -out "$1.pem" 2>/dev/null
}
make_cert() {  # NAME CA EXT
  openssl req -newkey rsa:2048 -nodes -subj "/CN=$1" -keyout "$1.key" -out "$1.csr" 2>/dev/null
  printf '%s\n' "$3" >"$1.ext"
  openssl x509 -req -in "$1.csr" -CA "$2.pem" -CAkey "$2.key" -CAcreateserial -days 2 \
    -extfile "$1.ext" -out "$1.pem" 2>/dev/null
}
