# Helpers of the CLI test scripts: PASS/FAIL lines and their counts, and checks of a command's
# exit code and output.
pass=0; fail=0
ok()  { pass=$((pass + 1)); echo "PASS: $*"; }
bad() { fail=$((fail + 1)); echo "FAIL: $*"; }

# expect CODE NAME -- command...: runs it, checks the exit code, keeps stdout and stderr in
# $out. With expect_timeout set (seconds), a command that runs longer fails (nothing may hang).
expect() {
  local code="$1" name="$2"; shift 3
  if [ -n "${expect_timeout:-}" ]; then out="$(timeout "$expect_timeout" "$@" 2>&1)"; else out="$("$@" 2>&1)"; fi
  local rc=$?
  if [ "$rc" -eq "$code" ]; then ok "$name (exit $rc)"; else bad "$name: exit $rc, expected $code"; echo "$out" | head -20; fi
}
# contains NAME TEXT: the last output contains TEXT.
contains() {
  if grep -qF -- "$2" <<<"$out"; then ok "$1: message has '$2'"; else bad "$1: message lacks '$2'"; echo "$out" | head -20; fi
}
