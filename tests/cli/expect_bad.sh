# Sourced by the hostile-input scripts as `source expect_bad.sh EXE WORK`: sets exe and work, enters a
# fresh WORK, zeroes $failures, and defines expect_bad_run "fragment of stderr" command args..., which
# runs the command there and counts a failure unless it exits 2, says the fragment on stderr and leaves
# no ./out behind.
set -u
exe="$1"
work="$2"
rm -rf "$work" && mkdir -p "$work" && cd "$work" || exit 1
failures=0
expect_bad_run() {
  local fragment="$1"
  shift
  rm -rf out
  "$@" > stdout.txt 2> stderr.txt
  local rc=$?
  if [ "$rc" -ne 2 ]; then
    echo "FAIL (exit $rc, expected 2): $*"; cat stderr.txt; failures=$((failures + 1)); return
  fi
  if ! grep -qF -- "$fragment" stderr.txt; then
    echo "FAIL (message): $* -> $(cat stderr.txt) (expected: $fragment)"; failures=$((failures + 1)); return
  fi
  if [ -e out ]; then echo "FAIL (wrote output): $*"; failures=$((failures + 1)); return; fi
  echo "ok: $* -> $(head -c 180 stderr.txt | tr '\n' ' ')"
}
