#!/usr/bin/env bash
# Progress that tells the truth, on a real run (03_wagner: 50 steps whose cost grows 2.2x as the
# wake grows): a line within 1 s of the start, a line naming each phase as it begins, plain
# lines (no carriage returns) when stderr is not a terminal, a redrawn bar when it is, and an
# ETA close to the remaining time from 10 % of the run on (where at least 0.5 s remain; printed
# times have 0.1 s resolution). The 30 % of the issue is held by the ETA on recorded runs
# (tests/unit/app/progress_eta_test.cpp, a fake clock); here, on the machine's own clock, 50 %
# (18-22 % measured on a quiet machine; a busy one slows a step's parallel sums unevenly).
# Usage: progress_test.sh UPANEL SOURCE_DIR WORK_DIR
set -u
upanel="$1"; src="$2"; work="$3"
rm -rf "$work"; mkdir -p "$work"
source "$(dirname "${BASH_SOURCE[0]}")/test_lib.sh"
readonly kEtaTolerance=0.50 kFirstLineSeconds=1.0

# Every line of stdout and stderr with the seconds since the start.
timed_run() {
  local start ms
  start=$(date +%s%N)
  "$upanel" run "$src/cases/03_wagner/case.yaml" --out "$work/run" 2>&1 | while IFS= read -r line; do
    ms=$((($(date +%s%N) - start) / 1000000))
    printf '%d.%03d %s\n' $((ms / 1000)) $((ms % 1000)) "$line"
  done > "$work/lines.txt"
}
timed_run
cat "$work/lines.txt"

first=$(head -1 "$work/lines.txt" | cut -d' ' -f1)
if awk -v a="$first" -v b="$kFirstLineSeconds" 'BEGIN { exit !(a <= b) }'; then ok "first line after $first s"; else bad "first line after $first s (> $kFirstLineSeconds s)"; fi
for phase in "reading the case" "building 1 bodies" "assembling and factorising the body system" "step 1/50" \
             "step 50/50 (100%)" "validation: comparing with 1 reference curve(s), after a steady solve" \
             "writing the report" "run directory: "; do
  if grep -qF -- "$phase" "$work/lines.txt"; then ok "phase line: $phase"; else bad "no line for: $phase"; fi
done
if grep -q $'\r' "$work/lines.txt"; then bad "carriage returns in non-terminal output"; else ok "plain lines in a pipe"; fi

# The ETA of each progress line against the time that really remained. The last line's elapsed
# time ends the stepping. The mean rate over the steps after the first is shown for comparison.
check_eta() {
  awk -v tol="$kEtaTolerance" '
    / step [0-9]+\/50 / {
      match($0, /step [0-9]+\/50/); k = substr($0, RSTART + 5, RLENGTH - 8) + 0
      match($0, /elapsed [0-9.]+/); e = substr($0, RSTART + 8, RLENGTH - 8) + 0
      match($0, /ETA [0-9.]+/); x = substr($0, RSTART + 4, RLENGTH - 4) + 0
      n++; K[n] = k; E[n] = e; X[n] = x
    }
    END {
      T = E[n]; worst = 0; worst_mean = 0; checked = 0
      for (i = 1; i < n; i++) {
        if (K[i] < 5) continue  # from 10 % of the run on
        left = T - E[i]
        if (left < 0.5) continue
        err = (X[i] - left) / left
        mean = (K[i] > 1) ? (E[i] - E[1]) / (K[i] - 1) * (50 - K[i]) : 0
        merr = (mean - left) / left
        printf "step %2d: ETA %.1f s, remaining %.1f s, error %+.0f %% (mean rate: %+.0f %%)\n", K[i], X[i], left, 100 * err, 100 * merr
        if (err < 0) err = -err
        if (merr < 0) merr = -merr
        if (err > worst) worst = err
        if (merr > worst_mean) worst_mean = merr
        checked++
      }
      printf "largest ETA error %.0f %% over %d lines (mean rate: %.0f %%)\n", 100 * worst, checked, 100 * worst_mean
      exit !(checked >= 5 && worst <= tol)
    }' "$work/lines.txt" > "$work/eta.txt"
}
check_eta
rc=$?
cat "$work/eta.txt"
if [ "$rc" -ne 0 ]; then
  # Another process taking a core slows a step's parallel sums by more than their share, most
  # at the start: one second run, whose result stands.
  echo "ETA off on the first run ($(tail -1 "$work/eta.txt")); the machine may be busy: one more run"
  rm -rf "$work/run"
  timed_run
  check_eta
  rc=$?
  cat "$work/eta.txt"
fi
if [ "$rc" -eq 0 ]; then ok "ETA within 50 % from 10 % on"; else bad "ETA: $(tail -1 "$work/eta.txt")"; fi

# On a terminal: one bar redrawn in place.
if command -v script >/dev/null; then
  script -qec "\"$upanel\" run \"$src/cases/03_wagner/case.yaml\" --out \"$work/tty\" --set time.steps=6 --set output.report=false" \
    /dev/null > "$work/tty.txt" 2>&1
  if grep -q $'\r'"wagner \[" "$work/tty.txt"; then ok "a bar redrawn on a terminal"; else bad "no redrawn bar on a terminal"; fi
else
  bad "script(1) is missing: the terminal mode is not tested"
fi

echo "$pass passed, $fail failed"
[ "$fail" -eq 0 ]
