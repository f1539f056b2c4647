#!/usr/bin/env bash
# Issue-4 benchmark: real-time jitter and shared-memory latency of a real
# three-process flight (`rotorlab fly`), at 24 steps/rev (~83 Hz) and at
# ~1 kHz (290 steps/rev), optionally with a cargo build running beside it.
#
#   benches/realtime.sh [SECONDS] [--load]
#
# Each flight is the full set of processes `rotorlab fly` starts: model,
# pilot station (holding the trim) and the visual bridge recording to
# flight.rrd. Prints one line per run from the flight's --summary-json.
set -euo pipefail
cd "$(dirname "$0")/.."
secs="${1:-60}"
load="${2:-}"
bin="${CARGO_TARGET_DIR:-target}/release/rotorlab"
cargo build --release -q
out="$(mktemp -d)"
if [ "$load" = "--load" ]; then
  # A from-scratch release build of rotorlab itself, on both cores.
  CARGO_TARGET_DIR="$out/beside" cargo build --release -q -j2 >/dev/null 2>&1 &
  beside=$!
  trap 'kill $beside 2>/dev/null || true' EXIT
  sleep 5
fi
run() {
  local tag="$1"; shift
  "$bin" fly --pilot hold 0,0,0,0 --duration "$secs" --input-log "$out/$tag-in.csv" \
    --summary-json "$out/$tag.json" "$@" >/dev/null 2>&1
  python3 - "$out/$tag.json" "$tag" <<'PY'
import json, sys
j = json.load(open(sys.argv[1]))
f = lambda s: f"{s['p50_us']:.0f}/{s['p99_us']:.0f}/{s['max_us']:.0f}"
print(f"{sys.argv[2]:<18} frames {j['frames']:>6}  overruns {j['overruns']:>3}  "
      f"lateness p50/p99/max {f(j['lateness']):>14} us  frame {f(j['frame_time']):>14} us  "
      f"state hop {f(j['state_hop']):>16} us  stick-to-state {f(j['stick_to_state']):>18} us  "
      f"input hop (lock-step) {j['input_hop_p50_us']:.0f}/{j['input_hop_p99_us']:.0f} us")
PY
}
echo "load: ${load:-none}; ${secs} s each"
run "83Hz"
run "1kHz" --steps-per-rev 290
run "83Hz-lockstep" --lockstep
run "lockstep-afap" --afap
