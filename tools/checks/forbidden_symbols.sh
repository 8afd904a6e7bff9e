#!/usr/bin/env bash
# forbidden_symbols.sh: fails when objects reference heap or exception symbols (ld/ list).
#
#   forbidden_symbols.sh LIST PARTIAL_OUT OBJECT...
# Partially links the objects into PARTIAL_OUT (ld -r, so references between them resolve),
# lists the undefined symbols left, and matches each against the regexes in LIST. On a match it
# names every object (and its source file) that references the symbol, and exits 1.
# LD and NM come from the environment (the toolchain's, e.g. aarch64-linux-gnu-ld).
set -u
list=$1; out=$2; shift 2
LD=${LD:-ld}; NM=${NM:-nm}
if [[ $# -eq 0 ]]; then
  echo "forbidden-symbols: no objects given" >&2; exit 2
fi
mkdir -p "$(dirname "$out")"
if ! "$LD" -r -o "$out" "$@"; then
  echo "forbidden-symbols: partial link failed" >&2; exit 2
fi
pattern=$(sed -e 's/#.*//' -e 's/[[:space:]]*$//' "$list" | awk 'NF' | paste -sd'|')
pattern="^(${pattern})\$"

undefined=$("$NM" -u "$out" | awk '{print $NF}')
bad=$(grep -E "$pattern" <<<"$undefined" | sort -u)
if [[ -z "$bad" ]]; then
  echo "forbidden-symbols: $# objects, no heap or exception references"
  exit 0
fi
while read -r sym; do
  pretty=$(c++filt "$sym" 2>/dev/null || echo "$sym")
  for obj in "$@"; do
    if "$NM" -u "$obj" | awk '{print $NF}' | grep -qxF -- "$sym"; then
      src=${obj#*/obj/}; src=${src%.o}.cc
      echo "forbidden-symbols: $src references $pretty [$sym] ($obj)" >&2
    fi
  done
done <<<"$bad"
echo "forbidden-symbols: FAILED: heap or exception symbols referenced (see ld/forbidden_symbols.txt)" >&2
exit 1
