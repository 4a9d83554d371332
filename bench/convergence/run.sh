#!/usr/bin/env bash
# Resolution convergence of the Christiansen 1993 shield's critical diameter (docs/validation.md,
# "Resolution convergence"): bench/convergence/c93-convergence.toml once per spacing, 1.27 mm
# bumper / N for each N given (default 4 6 8), one worker of one thread (the other core stays
# free), then the table of bench/convergence/summary.py. Not a CI test: 20-25 minutes on one
# core for 4, 6 and 8 (16 particles: hours). A killed run resumes with the same command. Usage:
#   bash bench/convergence/run.sh OUT/ [N ...]
# $SPHIELD_BUILD_DIR (default build/) names the binaries' build.
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
out=${1:?usage: run.sh OUT/ [N ...]}
shift
counts=("$@")
[ ${#counts[@]} -gt 0 ] || counts=(4 6 8)
bin=${SPHIELD_BUILD_DIR:-$root/build}/bin
mkdir -p "$out"
for n in "${counts[@]}"; do
  spacing=$(python3 -c "print(f'{1.27 / $n:.6g} mm')")
  echo "== $n particles through the bumper: spacing $spacing"
  start=$(date +%s)
  "$bin/sphield-study" "$root/bench/convergence/c93-convergence.toml" -o "$out/${n}p" \
    --workers 1 --threads-per-case 1 \
    --set "study.case_set=[\"case.spacing=\\\"$spacing\\\"\",\"output.snapshot_every=\\\"2 us\\\"\",\"output.vtk=false\"]"
  echo "== $n particles: $(( $(date +%s) - start )) s wall (this invocation)"
done
python3 "$root/bench/convergence/summary.py" "$out"
