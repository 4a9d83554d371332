#!/usr/bin/env bash
# Fails when a tracked source or document points outside the repository (the development team's
# sibling folder of data and design notes, which a user's clone does not have) or carries a
# tracker number (the word "issue" followed by a number): code and docs cite their primary
# sources by name and say what they mean. The patterns below are written with character classes
# so that this script does not match itself.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
cd "$root"
mapfile -t files < <(git ls-files |
  grep -E '\.(cpp|hpp|inc|h|md|toml|txt|cmake|sh|py|csv)$|CMakeLists\.txt$|^\.ci/')
outside='\.\./s[h]ared/|s[h]ared/(data|seed)/|REFEREN[C]E\.md|DESIG[N]\.md|STYL[E]\.md'
tracker='\b[Ii]ssue[s]? ?#?[0-9]+\b'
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
report "paths outside the repository" "$outside"
report "tracker numbers" "$tracker"
if [ "$found" -ne 0 ]; then exit 1; fi
echo "check-self-contained: ${#files[@]} files cite no path outside the repository and no tracker number"
