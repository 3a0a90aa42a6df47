#!/usr/bin/env bash
# Verification of every method against the reference on all volumes of ../shared/data and
# Data/, 10^6 rays each: prints one summary line per volume and iso-value.
# Usage: bench/verify_all.sh [RAYS]   (after scripts/test.sh has built build/bin/isokd)
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
isokd="$root/build/bin/isokd"
shared="$root/../shared/data"
rays="${1:-1000000}"
cases=(
  "$shared/engine.vti 120" "$shared/engine.vti 60" "$shared/engine.vti 200"
  "$shared/neghip.vti 40" "$shared/neghip.vti 150" "$shared/headsq.vti 500" "$shared/headsq.vti 1150"
  "$shared/nucleon.vti 30" "$shared/nucleon.vti 100" "$shared/fuel.vti 20" "$shared/fuel.vti 100"
  "$root/Data/marschner_lobb.vti 0.5" "$root/Data/sphere.vti 0" "$root/Data/torus.vti 0"
)
echo "# isokd verify, $rays rays per case, seed 1, $(date -u +%F), $(nproc) cores"
printf "%-22s %6s %10s %9s | %-24s | %-24s | %-24s | %-24s\n" volume iso "ref hits" grazing \
  "exact mism./grazing" "neubauer mism./grazing" "linear mism./grazing" "midpoint mism./grazing"
status=0
for c in "${cases[@]}"; do
  set -- $c
  json=$("$isokd" verify "$1" --iso "$2" --rays "$rays" --json) || status=1
  python3 - "$1" "$2" "$json" <<'PY'
import json, os, sys
name, iso, j = os.path.basename(sys.argv[1]), sys.argv[2], json.loads(sys.argv[3])
cells = ["%9d (%6.3f%%) / %d" % (j[m]["mismatches"], 100.0 * j[m]["mismatches"] / j[m]["rays"], j[m]["grazing"])
         for m in ("exact", "neubauer", "linear", "midpoint")]
print("%-22s %6s %10d %9d | %-24s | %-24s | %-24s | %-24s" % (
    name, iso, j["exact"]["reference_hits"], j["exact"]["grazing_rays"], *cells))
PY
done
exit $status
