#!/usr/bin/env bash
# scripts/lcm-spy starts on Java 17 (under Xvfb) and finds every type of lcmtypes/.
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
want=$(ls "$root"/lcmtypes/*.lcm | wc -l)
log=$(mktemp)
setsid xvfb-run -a "$root/scripts/lcm-spy" >"$log" 2>&1 &
pid=$!
found=""
for _ in $(seq 1 200); do
  found=$(sed -n 's/^Found \([0-9]*\) LCM types/\1/p' "$log")
  [ -n "$found" ] && break
  sleep 0.1
done
kill -- -"$pid" 2>/dev/null || true
wait "$pid" 2>/dev/null || true
echo "lcm-spy found ${found:-no} types; lcmtypes/ has $want"
if [ "${found:-0}" != "$want" ]; then
  cat "$log" >&2
  exit 1
fi
