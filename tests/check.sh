# Sourced by the shell tests: check DESCRIPTION COMMAND... counts a failed command;
# status_of COMMAND... runs it with its output in out.txt and err.txt and prints its status.
failures=0
check() {
  local what=$1
  shift
  if "$@"; then echo "ok: $what"; else echo "FAILED: $what"; failures=$((failures + 1)); fi
}
status_of() { "$@" >out.txt 2>err.txt; echo $?; }
