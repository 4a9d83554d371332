#!/usr/bin/env bash
# Fails when a tracked source or document points outside the repository (a "../shared/" path,
# the development team's REFERENCE.md) or carries a tracker number ("issue 4"): a user's clone
# has neither, so code and docs cite their primary sources and say what they mean.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
cd "$root"
mapfile -t files < <(git ls-files | grep -vE '^scripts/check-self-contained\.sh$' |
  grep -E '\.(cpp|hpp|inc|h|md|toml|txt|cmake|sh|py|csv)$|CMakeLists\.txt$|^\.ci/')
found=0
report() {
  local what=$1 pattern=$2
  local hits
  hits=$(grep -nIE "$pattern" "${files[@]}" 2>/dev/null || true)
  if [ -n "$hits" ]; then
    echo "check-self-contained: $what:" >&2
    echo "$hits" | sed 's/^/  /' | cut -c1-200 >&2
    found=1
  fi
}
report "paths outside the repository" '\.\./shared/|shared/data/|shared/seed/|REFERENCE\.md|DESIGN\.md|STYLE\.md'
report "tracker numbers" '\b[Ii]ssues? ?#?[0-9]+\b'
if [ "$found" -ne 0 ]; then exit 1; fi
echo "check-self-contained: ${#files[@]} files cite no path outside the repository and no tracker number"
