#!/usr/bin/env bash
# Whole-command wall time of `fq sweep` (process start to exit, every output written) on
# the box wing (seed 004's 0-14 000 m x 100-240 m/s) and, with the venv, JSBSim's 737
# (0-41 000 ft x M 0.3-0.82), at 10^2, 30^2 and 100^2 points and 1 and 2 threads; the
# median of 3 runs. Prints a markdown table.
#   scripts/bench_sweep.sh
set -euo pipefail
cd "$(dirname "$0")/.."
cargo build --release --quiet
FQ=target/release/fq
tmp="$(mktemp -d)"; trap 'rm -rf "$tmp"' EXIT
cases=("boxwing|data/boxwing.xml|0|14000|m|100|240|m/s")
if [ -x .venv/bin/python ]; then
    R="$(.venv/bin/python -c 'import jsbsim; print(jsbsim.get_default_root_dir())')"
    cases+=("737|$R/aircraft/737/737.xml|0|41000|ft|0.3|0.82|M")
fi
echo "| aircraft | grid | threads | wall, s (median of 3) | per point, ms | trimmed |"
echo "|---|---|---|---|---|---|"
for c in "${cases[@]}"; do
    IFS='|' read -r name model a0 a1 au s0 s1 su <<< "$c"
    for n in 10 30 100; do
        alt="$a0:$a1:$(python3 -c "print(($a1-$a0)/($n-1))")$au"
        spd="$s0:$s1:$(python3 -c "print(($s1-$s0)/($n-1)*(1+1e-12))")$su"
        for t in 1 2; do
            times=()
            for _ in 1 2 3; do
                t0=$(date +%s.%N)
                "$FQ" sweep "$model" --alt "$alt" --speed "$spd" --threads "$t" --class III \
                    --out "$tmp/out" > "$tmp/summary.txt" || [ $? -eq 1 ]
                t1=$(date +%s.%N)
                times+=("$(python3 -c "print($t1-$t0)")")
            done
            med=$(printf '%s\n' "${times[@]}" | sort -g | sed -n 2p)
            pts=$(grep -o '= [0-9]* points, [0-9]* trimmed' "$tmp/summary.txt" | head -1)
            np=$(echo "$pts" | awk '{print $2}')
            tr=$(echo "$pts" | awk '{print $4}')
            printf '| %s | %s | %s | %.2f | %.3f | %s of %s |\n' "$name" "${n}x${n}" "$t" "$med" \
                "$(python3 -c "print($med/$np*1000)")" "$tr" "$np"
        done
    done
done

times=()
for _ in 1 2 3; do
    t0=$(date +%s.%N)
    "$FQ" assess data/boxwing.xml --uncertainty data/boxwing/uncertainty.toml --samples 10000 \
        > /dev/null || [ $? -eq 1 ]
    t1=$(date +%s.%N)
    times+=("$(python3 -c "print($t1-$t0)")")
done
printf '\nuncertainty, box wing, 10 000 samples: %.2f s (median of 3)\n' \
    "$(printf '%s\n' "${times[@]}" | sort -g | sed -n 2p)"
