#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# Puts the main job's results into README.md: FOLDER/results.md (written by `granulartriax
# report`, with the commit and the settings that made it) between the README's
# <!-- results:begin --> and <!-- results:end --> lines, and the figures the README shows into
# docs/figures/ beside it. Run after `cmake --workflow --preset main`:
#   bash tools/update-readme-results.sh build/main/triaxial [README.md]
set -euo pipefail
folder=${1:?usage: tools/update-readme-results.sh FOLDER [README], FOLDER the output folder of granulartriax report}
readme=${2:-"$(cd "$(dirname "$0")/.." && pwd)/README.md"}
root="$(cd "$(dirname "$readme")" && pwd)"
results="$folder/results.md"
[ -f "$results" ] || { echo "update-readme-results: no $results (run granulartriax report on $folder)" >&2; exit 1; }
for marker in '<!-- results:begin -->' '<!-- results:end -->'; do
  [ "$(grep -cxF "$marker" "$readme")" = 1 ] || { echo "update-readme-results: $readme needs one line '$marker'" >&2; exit 1; }
done
figures=(load_response.png confinement_pressure.png strain_slices.png)
for f in "${figures[@]}"; do
  [ -f "$folder/$f" ] || { echo "update-readme-results: no $folder/$f (the report drew no figures?)" >&2; exit 1; }
done
tmp=$(mktemp "$readme.XXXXXX")
awk -v results="$results" '
  $0 == "<!-- results:begin -->" { print; while ((getline line < results) > 0) print line; skip = 1; next }
  $0 == "<!-- results:end -->" { skip = 0 }
  !skip { print }' "$readme" > "$tmp"
cat "$tmp" > "$readme" && rm "$tmp"
mkdir -p "$root/docs/figures"
for f in "${figures[@]}"; do cp "$folder/$f" "$root/docs/figures/$f"; done
echo "README.md: results of $folder ($(grep -o 'at commit [^,]*' "$results" | head -1)); figures copied to docs/figures/"
