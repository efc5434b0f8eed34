# Helpers of the CLI test scripts: PASS/FAIL lines and their counts.
pass=0; fail=0
ok()  { pass=$((pass + 1)); echo "PASS: $*"; }
bad() { fail=$((fail + 1)); echo "FAIL: $*"; }
