#!/usr/bin/env bash
# Issue-5 benchmark: does the visual bridge keep up, logging every frame to
# a .rrd and publishing it on Zenoh, with an 83 Hz and a 1 kHz model? And
# the Zenoh latency from the model's publish to a loopback subscriber
# (`rotorlab watch`).
#
#   benches/bridge.sh [SECONDS]
set -euo pipefail
cd "$(dirname "$0")/.."
secs="${1:-20}"
bin="${CARGO_TARGET_DIR:-target}/release/rotorlab"
cargo build --release -q
out="$(mktemp -d)"
for spr in 24 290; do
  port="$(python3 -c 'import socket; s=socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])')"
  "$bin" fly --pilot hold 0,0,0,0 --duration "$secs" --steps-per-rev "$spr" \
    --rerun save "$out/b$spr.rrd" --zenoh --zenoh-listen "tcp/127.0.0.1:$port" \
    --input-log "$out/in.csv" --summary-json "$out/f$spr.json" 2> "$out/fly$spr.txt" &
  fly=$!
  sleep 3
  "$bin" watch --connect "tcp/127.0.0.1:$port" --every 1000 --duration "$((secs + 30))" \
    > /dev/null 2> "$out/watch$spr.txt" || true
  wait "$fly"
  echo "$spr steps/rev: $(grep -h 'visual bridge:' "$out/fly$spr.txt"); $(grep -h '^watch:' "$out/watch$spr.txt"); rrd $(du -h "$out/b$spr.rrd" | cut -f1)"
done
