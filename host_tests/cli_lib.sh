# cli_lib.sh - the common start of the CLI test scripts (cli_*_test.sh, cli_test.sh).
# Sourced as   . "$(dirname "$0")/cli_lib.sh" NAME "$1"   it sets DEMSIM (the demsim
# under test, made absolute), makes a temporary directory that is removed at exit and
# enters it, and defines ok/bad and their counters; the script ends with cli_finish,
# which prints "NAME: N passed, M failed" and fails when any check failed.
CLI_NAME=$1
DEMSIM=${2:?usage: $CLI_NAME test script: path/to/demsim}
case $DEMSIM in /*) ;; *) DEMSIM=$PWD/$DEMSIM ;; esac
TMP=$(mktemp -d "${TMPDIR:-/tmp}/${CLI_NAME}_test.XXXXXX") || exit 1
trap 'rm -rf "$TMP"' EXIT
cd "$TMP" || exit 1

passed=0
failed=0
ok()  { echo "ok   $1"; passed=$((passed + 1)); }
bad() { echo "FAIL $1${2:+: $2}"; failed=$((failed + 1)); }
cli_finish() {
  echo "$CLI_NAME: $passed passed, $failed failed"
  [ $failed -eq 0 ]
}
