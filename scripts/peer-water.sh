#!/usr/bin/env bash
# Times wgpu's own `water` example (planar reflection), the peer of docs/performance.md,
# under Xvfb on the machine's Vulkan driver (lavapipe here), at a given window size.
#
# Usage: scripts/peer-water.sh W H SECONDS
# Prints: peer water example WxH: median frame time X ms over N samples
# (frame-time samples logged before the resize are discarded, then the first 2 after it are
# skipped as warm-up). Needs xvfb-run, xdotool and the example built once, e.g.:
#   a snapshot of gfx-rs/wgpu (64a61ee was used), with the git dependencies `noise` (root
#   Cargo.toml) and `rspirv` (naga/Cargo.toml) replaced by `noise = "0.8"` and
#   `rspirv = "0.11"`, then `cargo +stable build --release -p wgpu-examples`
#   (the repository's toolchain file pins an old compiler); about 9 minutes on 2 cores.
# PEER_BIN is the built binary [default: /work/peer/target/release/wgpu-examples].
set -euo pipefail
if [ $# -ne 3 ]; then echo "usage: $0 W H SECONDS" >&2; exit 2; fi
W=$1 H=$2 SECS=$3
BIN=${PEER_BIN:-/work/peer/target/release/wgpu-examples}
if [ ! -x "$BIN" ]; then echo "$0: no wgpu-examples binary at $BIN (set PEER_BIN; see the header for how to build it)" >&2; exit 2; fi
WORK=$(mktemp -d /tmp/time_peer.XXXXXX)
LOG=$WORK/app.log
MARK=$WORK/mark
export XDG_RUNTIME_DIR=${XDG_RUNTIME_DIR:-/tmp/xdg-runtime-$(id -u)}
mkdir -p -m 700 "$XDG_RUNTIME_DIR"
export RUST_LOG=wgpu_examples=info WGPU_BACKEND=vulkan BIN W H SECS LOG MARK

xvfb-run -a -s "-screen 0 1920x1080x24" bash -c '
  "$BIN" water >"$LOG" 2>&1 &
  APP=$!
  WID=$(timeout 60 xdotool search --sync --name "^water$" | head -n1) || true
  if [ -z "$WID" ]; then echo "window not found" >&2; kill $APP 2>/dev/null; exit 1; fi
  xdotool windowsize "$WID" "$W" "$H"
  sleep 0.5
  xdotool getwindowgeometry "$WID" | sed "s/^/[time_peer] /" >&2
  grep -c "Frame time" "$LOG" >"$MARK" || true
  sleep "$SECS"
  kill $APP 2>/dev/null || true
  wait $APP 2>/dev/null || true
' || { echo "run failed; log:" >&2; tail -20 "$LOG" >&2; exit 1; }

SKIP=$(( $(cat "$MARK" 2>/dev/null || echo 0) + 2 ))
VALS=$(grep -o "Frame time [0-9.]*ms" "$LOG" | sed 's/Frame time //; s/ms//' | tail -n +$((SKIP + 1)) || true)
N=$(printf '%s\n' "$VALS" | grep -c . || true)
if [ "$N" -eq 0 ]; then echo "no frame time samples; log:" >&2; tail -20 "$LOG" >&2; exit 1; fi
MED=$(printf '%s\n' "$VALS" | sort -g | awk '{a[NR]=$1} END{ if (NR%2) m=a[(NR+1)/2]; else m=(a[NR/2]+a[NR/2+1])/2; printf "%.2f", m }')
echo "peer water example ${W}x${H}: median frame time ${MED} ms over ${N} samples"
[ -n "${KEEP_LOG:-}" ] && echo "log: $LOG" >&2 || rm -rf "$WORK"
