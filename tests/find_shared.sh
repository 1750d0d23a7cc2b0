# Sourced by the tests that use ../shared (external test material, never copied here):
# sets `shared` to it, or to "" when it is not there. It is looked for next to the project
# (SOURCE_DIR/..), next to the repository a clone came from (CI's), or at BLOCKFLOW_SHARED.
# Usage: find_shared SOURCE_DIR FILE_INSIDE_SHARED
find_shared() {
  local source=$1 inside=$2 origin candidate
  local candidates=("${BLOCKFLOW_SHARED:-}" "$source/../shared")
  origin=$(git -C "$source" remote get-url origin 2>/dev/null || true)
  [ -d "$origin" ] && candidates+=("$origin/../shared")
  shared=
  for candidate in "${candidates[@]}"; do
    if [ -n "$candidate" ] && [ -e "$candidate/$inside" ]; then
      shared=$(cd "$candidate" && pwd)
      return 0
    fi
  done
}
