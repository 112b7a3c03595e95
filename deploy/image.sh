#!/usr/bin/env bash
# Builds and tests the lcplan-server container image.
#
#   deploy/image.sh build    build IMAGE from the Dockerfile (`make image`)
#   deploy/image.sh test     run the built image's entrypoint and check it really serves (and
#                            that the experiment Job's configs and maps are in it)
#   deploy/image.sh base     make the Debian base images locally (mmdebstrap), if none exist
#   deploy/image.sh size     print the image's size
#
# Environment:
#   IMAGE           the image name (default lcplan-server:0.1.0)
#   BUILD_BASE      the build stage's base image (default debian:bookworm; pin: ...@sha256:...)
#   RUNTIME_BASE    the runtime stage's base image (default debian:bookworm-slim)
#   IMAGE_TOOL      docker, buildah or podman (default: the first that works, in that order;
#                   docker counts only when its daemon answers)
#   STORAGE_DRIVER  podman/buildah storage driver (default vfs, which works without overlayfs)
#   BUILD_DIR       where the host's lcplan client is (default build; `test` uses bin/lcplan)
#
# `build` needs the base images debian:bookworm and debian:bookworm-slim. Without a registry,
# `base` makes them from Debian's packages: mmdebstrap bookworm (build stage) and its minbase
# variant with merged /usr, without docs, man pages and locales (runtime stage), imported under
# those names.
#
# `test` with docker runs the container; with podman or buildah (where containers may not start,
# e.g. in an unprivileged sandbox) it mounts the image's root filesystem and runs the image's
# ENTRYPOINT + CMD under chroot as the image's USER with the image's environment. Either way it
# adds only `--listen 127.0.0.1:0 --metrics-listen 127.0.0.1:0` (so a flag given to the image must
# override its LCPLAN_* defaults), waits for gRPC health, plans one Berlin problem and one Predict
# through the host's lcplan client, scrapes /metrics, checks the server wrote no file in the
# image, sends SIGTERM and requires exit code 0.
set -euo pipefail

ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
IMAGE="${IMAGE:-lcplan-server:0.1.0}"
STORAGE_DRIVER="${STORAGE_DRIVER:-vfs}"
BUILD_DIR="${BUILD_DIR:-$ROOT/build}"
# The Dockerfile's base images (its ARGs); pin them by digest with NAME:TAG@sha256:DIGEST, which
# a registry resolves (nothing is made locally for a pinned base).
BUILD_BASE="${BUILD_BASE:-debian:bookworm}"
RUNTIME_BASE="${RUNTIME_BASE:-debian:bookworm-slim}"

fail() {
  echo "image.sh: $*" >&2
  exit 1
}

pick_tool() {
  if [ -n "${IMAGE_TOOL:-}" ]; then
    command -v "$IMAGE_TOOL" >/dev/null || fail "IMAGE_TOOL=$IMAGE_TOOL is not installed"
    echo "$IMAGE_TOOL"
    return
  fi
  if command -v docker >/dev/null && docker info >/dev/null 2>&1; then
    echo docker
  elif command -v buildah >/dev/null; then
    echo buildah
  elif command -v podman >/dev/null; then
    echo podman
  else
    fail "no image tool: install docker, podman or buildah (Debian: apt-get install buildah)"
  fi
}

TOOL="$(pick_tool)"

# The tool with its storage options (podman and buildah share the same local storage).
tool() {
  case "$TOOL" in
    docker) docker "$@" ;;
    *) "$TOOL" --storage-driver "$STORAGE_DRIVER" "$@" ;;
  esac
}

# Podman and buildah name local images as registries would; the Dockerfile's short names
# (debian:bookworm) resolve to docker.io/library/..., so the local base images carry that name.
qualified() {
  case "$1" in
    */*) echo "$1" ;;
    *) echo "docker.io/library/$1" ;;
  esac
}

has_image() {  # NAME as given (buildah/podman resolve a short name to localhost/...), or qualified
  case "$TOOL" in
    docker) docker image inspect "$1" >/dev/null 2>&1 ;;
    buildah) tool inspect --type image "$1" >/dev/null 2>&1 \
      || tool inspect --type image "$(qualified "$1")" >/dev/null 2>&1 ;;
    podman) tool image exists "$1" || tool image exists "$(qualified "$1")" ;;
  esac
}

import_tar() {  # TAR NAME
  case "$TOOL" in
    docker) docker import "$1" "$2" >/dev/null ;;
    podman) tool import "$1" "$(qualified "$2")" >/dev/null ;;
    buildah)
      # buildah has no import: a scratch container, the tar unpacked into it, committed.
      local c
      c="$(tool from scratch)"
      tool add "$c" "$1" / >/dev/null
      tool config --cmd /bin/bash "$c"
      tool commit --quiet "$c" "$(qualified "$2")" >/dev/null
      tool rm "$c" >/dev/null
      ;;
  esac
}

cmd_base() {
  local missing=()
  has_image "$BUILD_BASE" || missing+=("$BUILD_BASE")
  has_image "$RUNTIME_BASE" || missing+=("$RUNTIME_BASE")
  [ ${#missing[@]} -eq 0 ] && return 0
  command -v mmdebstrap >/dev/null \
    || fail "base images ${missing[*]} are missing and mmdebstrap is not installed to make them (apt-get install mmdebstrap), nor could they be pulled"
  local tmp
  tmp="$(mktemp -d)"
  trap 'rm -rf "$tmp"' RETURN
  local name
  for name in "${missing[@]}"; do
    echo "image.sh: making base image $name with mmdebstrap" >&2
    if [ "$name" = "$BUILD_BASE" ]; then
      mmdebstrap --quiet bookworm "$tmp/base.tar"
    else
      # merged-usr hook: /usr merged by the usr-is-merged package, not usrmerge (which would
      # pull perl into the image).
      mmdebstrap --quiet --variant=minbase --hook-dir=/usr/share/mmdebstrap/hooks/merged-usr \
        --dpkgopt='path-exclude=/usr/share/doc/*' --dpkgopt='path-exclude=/usr/share/man/*' \
        --dpkgopt='path-exclude=/usr/share/locale/*' --dpkgopt='path-exclude=/usr/share/info/*' \
        bookworm "$tmp/base.tar"
    fi
    import_tar "$tmp/base.tar" "$name"
    rm -f "$tmp/base.tar"
  done
}

cmd_build() {
  local args=(--build-arg "BUILD_BASE=$BUILD_BASE" --build-arg "RUNTIME_BASE=$RUNTIME_BASE")
  # Local bases (made by `base` when missing) unless pinned by digest, which only a registry has.
  local pull=never
  case "$BUILD_BASE$RUNTIME_BASE" in *@sha256:*) pull=missing ;; *) [ "$TOOL" = docker ] || cmd_base ;; esac
  echo "image.sh: building $IMAGE with $TOOL from $BUILD_BASE and $RUNTIME_BASE" >&2
  case "$TOOL" in
    docker) docker build "${args[@]}" -t "$IMAGE" "$ROOT" ;;
    podman) tool build --pull="$pull" --isolation chroot "${args[@]}" -t "$IMAGE" "$ROOT" ;;
    buildah)  # buildah 1.28 (Debian 12): --pull-never, else it pulls what is missing
      local never=()
      [ "$pull" = never ] && never=(--pull-never)
      tool bud "${never[@]}" --isolation chroot --layers=false "${args[@]}" -t "$IMAGE" "$ROOT"
      ;;
  esac
  cmd_size
}

cmd_size() {
  local bytes
  case "$TOOL" in
    docker) bytes="$(docker image inspect --format '{{.Size}}' "$IMAGE")" ;;
    *) bytes="$(tool inspect --type image --format '{{.Size}}' "$IMAGE" 2>/dev/null \
      || tool images --noheading --format '{{.Size}}' "$IMAGE")" ;;
  esac
  echo "image.sh: $IMAGE is $bytes"
}

# --- test ------------------------------------------------------------------------------------

CLIENT="$BUILD_DIR/bin/lcplan"
SERVER_PID=""
CONTAINER=""
LOG=""

cleanup() {
  if [ -n "$SERVER_PID" ] && kill -0 "$SERVER_PID" 2>/dev/null; then
    kill -KILL "$SERVER_PID" 2>/dev/null || true
  fi
  if [ -n "$CONTAINER" ]; then
    case "$TOOL" in
      docker) docker rm -f "$CONTAINER" >/dev/null 2>&1 || true ;;
      *)
        tool umount "$CONTAINER" >/dev/null 2>&1 || true
        tool rm "$CONTAINER" >/dev/null 2>&1 || true
        ;;
    esac
  fi
  [ -n "$LOG" ] && rm -f "$LOG"
  return 0
}

# Image config field as JSON (Entrypoint, Cmd, Env, User), read from the image itself.
image_config() {
  local pick='import json, sys; print(json.dumps(CONFIG.get(sys.argv[1])))'
  case "$TOOL" in
    docker) docker image inspect "$IMAGE" | python3 -c "${pick/CONFIG/json.load(sys.stdin)[0][\"Config\"]}" "$1" ;;
    podman) tool image inspect "$IMAGE" | python3 -c "${pick/CONFIG/json.load(sys.stdin)[0][\"Config\"]}" "$1" ;;
    buildah) tool inspect --type image "$IMAGE" | python3 -c "${pick/CONFIG/json.load(sys.stdin)[\"OCIv1\"][\"config\"]}" "$1" ;;
  esac
}

json_lines() {  # a JSON array of strings -> one per line (null/[] -> nothing)
  python3 -c 'import json,sys; [print(x) for x in (json.load(sys.stdin) or [])]'
}

port_from_log() {  # PATTERN
  sed -n "s/.*$1 \([0-9][0-9]*\).*/\1/p" "$LOG" | head -n 1
}

ROOTFS=""
image_has_file() {  # PATH: a regular file in the image (the chroot's mount, or a container's test)
  case "$TOOL" in
    docker) docker run --rm --entrypoint /usr/bin/test "$IMAGE" -f "$1" ;;
    *) [ -f "$ROOTFS$1" ] ;;
  esac
}

cmd_test() {
  [ -x "$CLIENT" ] || fail "$CLIENT is missing: build the host client first (make build)"
  has_image "$IMAGE" || fail "image $IMAGE not found: build it first (deploy/image.sh build)"
  trap cleanup EXIT
  LOG="$(mktemp)"
  local extra=(--listen 127.0.0.1:0 --metrics-listen 127.0.0.1:0)
  local user
  user="$(image_config User | python3 -c 'import json,sys; print(json.load(sys.stdin) or "")')"
  [ -n "$user" ] && [ "$user" != root ] && [ "$user" != 0 ] || fail "the image runs as root (USER '$user')"

  if [ "$TOOL" = docker ]; then
    # Host networking keeps every address on this machine's loopback.
    CONTAINER="$(docker run -d --network host --read-only "$IMAGE" "${extra[@]}")"
    docker logs -f "$CONTAINER" >"$LOG" 2>&1 &
  else
    CONTAINER="$(tool from --pull-never "$IMAGE")"
    local rootfs
    rootfs="$(tool mount "$CONTAINER")"
    ROOTFS="$rootfs"
    local argv=() envs=()
    mapfile -t argv < <(image_config Entrypoint | json_lines)
    local cmd=()
    mapfile -t cmd < <(image_config Cmd | json_lines)
    mapfile -t envs < <(image_config Env | json_lines)
    [ ${#argv[@]} -gt 0 ] || fail "the image has no ENTRYPOINT"
    touch "$LOG.stamp"
    sleep 1
    env -i "${envs[@]}" chroot --userspec="$user" "$rootfs" "${argv[@]}" "${cmd[@]}" "${extra[@]}" \
      >"$LOG" 2>&1 &
    SERVER_PID=$!
  fi

  local port="" mport=""
  for _ in $(seq 1 600); do
    port="$(port_from_log 'listening on port')"
    [ -n "$port" ] && break
    if [ -n "$SERVER_PID" ] && ! kill -0 "$SERVER_PID" 2>/dev/null; then
      cat "$LOG" >&2
      fail "the server exited during start-up"
    fi
    sleep 0.1
  done
  [ -n "$port" ] || { cat "$LOG" >&2; fail "the server never reported its port"; }
  local addr="127.0.0.1:$port"
  "$CLIENT" health --server "$addr" --wait-ms 120000 >/dev/null \
    || { cat "$LOG" >&2; fail "the server on $addr never became SERVING"; }
  mport="$(port_from_log 'metrics on port')"
  [ -n "$mport" ] && [ "$mport" != 0 ] || fail "the server reported no metrics port"
  echo "image.sh: SERVING on $addr, metrics on 127.0.0.1:$mport" >&2

  local out
  out="$("$CLIENT" plan --server "$addr" --json --map Berlin_1_512 --model second_order \
    --planner dirt_ma --blossom 8 --start 28.35,48.65,-1.75,0,0 --goal 21.45,11.15 \
    --budget-ms 3000 --seed 1)" || fail "Plan on Berlin_1_512 failed"
  grep -q '"outcome"' <<<"$out" || fail "Plan answer has no outcome: $out"
  echo "image.sh: plan: ${out:0:300}" >&2
  out="$("$CLIENT" predict --server "$addr" --json --model second_order --state 10,10,0,0,0 \
    --waypoint 11,10.5,0.3,0.2,0.2)" || fail "Predict failed"
  echo "image.sh: predict: ${out:0:300}" >&2
  # What the experiment Job reads (deploy/k8s/experiment): the configs and their maps' .map files.
  local f
  for f in paper.yaml quick.yaml problems.yaml data/maps/Berlin_1_512.map \
    data/maps/Boston_1_512.map data/maps/London_1_512.map; do
    image_has_file "/opt/lcplan/experiments/$f" \
      || fail "the image lacks /opt/lcplan/experiments/$f (the experiment Job reads it)"
  done

  if [ -n "$SERVER_PID" ]; then
    local child
    child="$(pgrep -P "$SERVER_PID" | head -n 1 || true)"
    [ -n "$child" ] && echo "image.sh: server memory: $(grep VmRSS "/proc/$child/status" | tr -s ' ')" >&2
  fi
  local metrics
  metrics="$(curl -fsS "http://127.0.0.1:$mport/metrics")" || fail "scraping /metrics failed"
  for series in 'grpc_server_handled_total{.*grpc_code="OK".*grpc_method="Plan".*} 1' \
    'grpc_server_handled_total{.*grpc_code="OK".*grpc_method="Predict".*} 1' \
    'lcplan_inflight_plans 0'; do
    grep -Eq "^${series}\$" <<<"$metrics" \
      || fail "/metrics lacks a sample matching /$series/"
  done

  local code=0
  if [ -n "$SERVER_PID" ]; then
    # The server writes no file at run time, so a read-only root filesystem works.
    local written
    written="$(find "$rootfs" -xdev -newer "$LOG.stamp" \( -type f -o -type l \) -print | head)"
    rm -f "$LOG.stamp"
    [ -z "$written" ] || fail "the server wrote files into the image: $written"
    kill -TERM "$SERVER_PID"
    wait "$SERVER_PID" || code=$?
    SERVER_PID=""
  else
    docker kill --signal TERM "$CONTAINER" >/dev/null
    code="$(docker wait "$CONTAINER")"
  fi
  [ "$code" -eq 0 ] || { cat "$LOG" >&2; fail "after SIGTERM the server exited with $code, not 0"; }
  grep -q 'stopped' "$LOG" || { cat "$LOG" >&2; fail "the server did not log its drain"; }
  echo "image.sh: test passed (plan, predict, metrics, SIGTERM -> exit 0) with $TOOL"
}

case "${1:-}" in
  base) cmd_base ;;
  build) cmd_build ;;
  test) cmd_test ;;
  size) cmd_size ;;
  *)
    echo "usage: $0 build|test|base|size   (IMAGE=$IMAGE)" >&2
    exit 2
    ;;
esac
