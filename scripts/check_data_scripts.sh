#!/usr/bin/env bash
# Rerun the scripts that generate committed data and fail if any output changes:
#   data/published/make_models.py, data/published/check.py (which also exits 1 when a
#   published short period, Dutch roll or roll root is more than 1 % off in JSBSim),
#   data/published/resolve_sources.py (the recomputations that decide between disagreeing
#   transcriptions of the Navion and Citation roots), data/boxwing/derive.py,
#   data/boxwing/jsbsim_check.py.
# They run on a copy of data/ in a temporary directory (each writes beside itself), and the
# copy is compared with the committed data/: byte for byte, or JSON numbers within rtol 1e-10
# (see below). About 4 s on 2 cores.
#
#   scripts/check_data_scripts.sh [PYTHON]     (default: .venv/bin/python)
set -euo pipefail
cd "$(dirname "$0")/.."
ROOT="$(pwd)"
PY="${1:-$ROOT/.venv/bin/python}"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
cp -r data "$tmp/data"
status=0
for s in data/published/make_models.py data/published/check.py data/published/resolve_sources.py \
         data/boxwing/derive.py data/boxwing/jsbsim_check.py; do
    if [ ! -f "$s" ]; then
        echo "$s: not in this tree, not run"
        continue
    fi
    t0=$(date +%s%N)
    if (cd "$tmp" && "$PY" "$s" >"$tmp/$(basename "$s").log" 2>&1); then
        echo "$s: ok ($(( ($(date +%s%N) - t0) / 1000000 )) ms)"
    else
        echo "$s: FAILED"; tail -20 "$tmp/$(basename "$s").log"; status=1
    fi
done
# Byte-identical, or (JSON files only) equal but for the last bits of floating-point numbers:
# JSBSim's and numpy's results move by a few ulps between CPUs (libm's code paths differ
# with the CPU's vector extensions; seen on 2026-12-22: the box wing's thrust differed by
# 4e-14 relative; relative errors, differences of close numbers, by up to 1.4e-11). Anything else is a difference.
if diff -rq data "$tmp/data" >"$tmp/diff.txt"; then
    echo "every output identical to the committed data/"
elif "$PY" - "$ROOT" "$tmp" "$tmp/diff.txt" <<'PYEOF'
import json, re, sys
from pathlib import Path
sys.path.insert(0, str(Path(sys.argv[1]) / "scripts"))
from compare_fixtures import diff
RTOL, ATOL = 1e-10, 1e-13
bad = 0
for line in Path(sys.argv[3]).read_text().splitlines():
    m = re.fullmatch(r"Files (\S+) and (\S+) differ", line)
    if not m or not m.group(1).endswith(".json"):
        print(line); bad += 1; continue
    out = []
    diff(json.loads(Path(m.group(1)).read_text()), json.loads(Path(m.group(2)).read_text()), "", RTOL, ATOL, out)
    if out:
        print(f"{m.group(1)}: " + "; ".join(out[:10])); bad += 1
    else:
        print(f"{m.group(1)}: equal within rtol {RTOL:g} (last-bit differences only)")
sys.exit(1 if bad else 0)
PYEOF
then
    echo "every output equal to the committed data/ (JSON numbers within rtol 1e-10, atol 1e-13)"
else
    echo "the committed data differ from what the scripts write now:"
    status=1
fi
exit $status
