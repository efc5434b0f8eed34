#!/bin/bash
# Long-run soak: a free-wake run of 500, 1000 and 2000 steps with the far wake
# truncated (wake.max_rows), recording peak memory (max RSS) and wall time of each, so memory
# growth with run length can be read off. usage: bench/soak.sh [UPANEL_BINARY] [OUT_DIR]
set -euo pipefail
bin=${1:-build/release/app/upanel}
out=${2:-/tmp/upanel_soak}
mkdir -p "$out"
cat > "$out/soak.yaml" <<'YAML'
name: soak
description: "AR 6 wing, impulsive start, free wake truncated at 60 rows (soak test)"
bodies:
  - name: wing
    placement: {attitude_deg: [0, 5, 0]}
    motion: {velocity: [-10, 0, 0]}
    geometry: {type: wing, span: 6, chord: 1, chordwise_panels: 8, spanwise_panels: 12}
time: {dt: 0.02, steps: 2000}
wake: {max_rows: 60}
output: {snapshot_every: 100, section_loads: true, report: false}
YAML
printf "%-6s %-12s %-10s %-8s\n" steps max_rss_kB wall_s status
for n in 500 1000 2000; do
  /usr/bin/time -f "%M %e" -o "$out/time_$n" "$bin" run "$out/soak.yaml" --set time.steps=$n --out "$out/run_$n" \
    > "$out/log_$n" 2>&1 || true
  read -r rss wall < "$out/time_$n"
  status=$(grep -o "status: [a-z ]*" "$out/log_$n" | head -1 | cut -d' ' -f2-)
  printf "%-6s %-12s %-10s %-8s\n" "$n" "$rss" "$wall" "$status"
done
