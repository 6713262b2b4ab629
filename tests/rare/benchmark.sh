#!/bin/sh
# SPDX-License-Identifier: MIT
# Issue 28's side-by-side benchmark, our half: `fracdamp rare` on the Au &
# Beck SDOF (docs/rare-events/au-beck.model: w = 7.85 rad/s, zeta = 0.02;
# --forcing white --S0 1 --dt 0.02 --t-end 30), subset simulation with N =
# 1000 per level and p0 = 0.1, over SEEDS seeds (default 12), at the
# barriers BARRIERS (default 1.6 2.1 2.5). Prints per barrier: the mean Pf
# over the seeds beside the ISEE reference (tests/rare/isee_reference.py),
# the spread (std / mean over the seeds, n - 1), the mean reported c.o.v.,
# the mean and the least wall time of the whole process (the least is the
# steadier figure on a shared machine), the mean model evaluations and
# levels, and the evaluations' bound N (1 + (1 - p0)(m - 1)) at the mean m.
# The peer's half is tests/rare/openturns_peer.py.
#
# usage: tests/rare/benchmark.sh [FRACDAMP] [extra fracdamp rare options]
#   FRACDAMP defaults to build/gcc/lib/fracdamp; env SEEDS, BARRIERS, MOVE
#   (aCS | mma, default the CLI's), RUNS=FILE keeps every run's row,
#   TRACE=FILE every level's 'barrier,seed,level,threshold,pf' (pf the
#   running estimate of P(Y >= threshold), as openturns_peer.py --trace).
# Timing is no test: run it on a quiet machine (nice it on a shared one).
set -eu

here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
exe=${1:-$root/build/gcc/lib/fracdamp}
[ $# -gt 0 ] && shift
seeds=${SEEDS:-12}
barriers=${BARRIERS:-"1.6 2.1 2.5"}
model=$root/docs/rare-events/au-beck.model
[ -x "$exe" ] || { echo "benchmark.sh: no executable $exe" >&2; exit 77; }

tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT INT TERM
move=
[ -n "${MOVE:-}" ] && move="--move $MOVE"

echo "barrier,seed,pf,cov,levels,samples,time_s" > "$tmp/runs.csv"
echo "barrier,seed,level,threshold,pf" > "$tmp/levels.csv"
for b in $barriers; do
    s=1
    while [ "$s" -le "$seeds" ]; do
        t0=$(date +%s.%N)
        # shellcheck disable=SC2086
        "$exe" rare --model "$model" --forcing white --S0 1 --dt 0.02 --t-end 30 \
            --barrier "x=$b" --level-samples 1000 --p0 0.1 --seed "$s" --quiet \
            $move "$@" --out "$tmp/out.csv" --trace "$tmp/trace.csv"
        t1=$(date +%s.%N)
        # quantity,barrier,level,threshold,p_level,cov_level,acceptance
        awk -F, -v b="$b" -v s="$s" 'NR == 1 { p = 1 } NR > 1 { p *= $5;
            printf "%s,%d,%s,%s,%.6e\n", b, s, $3, $4, p }' "$tmp/trace.csv" >> "$tmp/levels.csv"
        # quantity,barrier,pf,cov,lo,hi,levels,samples
        awk -F, -v b="$b" -v s="$s" -v t0="$t0" -v t1="$t1" \
            'NR == 2 { printf "%s,%d,%s,%s,%s,%s,%.4f\n", b, s, $3, $4, $7, $8, t1 - t0 }' \
            "$tmp/out.csv" >> "$tmp/runs.csv"
        s=$((s + 1))
    done
done
[ -n "${RUNS:-}" ] && cp "$tmp/runs.csv" "$RUNS"
[ -n "${TRACE:-}" ] && cp "$tmp/levels.csv" "$TRACE"

# The ISEE references (tests/rare/isee_reference.py, default seed, 100000
# samples a barrier: c.o.v. 0.39 %, 0.31 %, 0.26 %)
awk -F, '
BEGIN {
    ref["1.6"] = 8.3232e-3; ref["2.1"] = 3.4765e-5; ref["2.5"] = 1.3194e-7
    printf "%-5s %-11s %-10s %-7s %-8s %-8s %-7s %-7s %-8s %-6s %-8s\n", "b", "mean_Pf", \
        "reference", "ratio", "spread", "rep_cov", "time_s", "min_s", "evals", "levels", "bound"
}
NR > 1 {
    b = $1; n[b]++; pf[b, n[b]] = $3; sum[b] += $3; cov[b] += $4
    lev[b] += $5; ev[b] += $6; t[b] += $7
    if (!(b in tmin) || $7 < tmin[b]) tmin[b] = $7
    if (!(b in seen)) { seen[b] = 1; order[++nb] = b }
}
END {
    for (i = 1; i <= nb; i++) {
        b = order[i]; m = sum[b] / n[b]; ss = 0
        for (k = 1; k <= n[b]; k++) ss += (pf[b, k] - m) ^ 2
        spread = (n[b] > 1 && m > 0) ? sqrt(ss / (n[b] - 1)) / m : 0
        r = (b in ref) ? ref[b] : 0
        lm = lev[b] / n[b]
        printf "%-5s %-11.4e %-10.3e %-7.3f %-8.3f %-8.3f %-7.3f %-7.3f %-8.0f %-6.2f %-8.0f\n", \
            b, m, r, (r > 0 ? m / r : 0), spread, cov[b] / n[b], t[b] / n[b], tmin[b], \
            ev[b] / n[b], lm, 1000 * (1 + 0.9 * (lm - 1))
    }
}' "$tmp/runs.csv"
