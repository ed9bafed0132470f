#!/usr/bin/env bash
# `mpirun -np 2 hale-mpi` on the shipped takeoff campaign (the real closed-loop simulator) writes
# the same files, byte for byte, as `hale mc` on one thread; a campaign whose rank-1 journal lost
# runs is resumed under MPI to the same files; bad input ends the MPI job with exit code 2.
# Usage: hale_mpi_matches_hale_mc.sh HALE HALE_MPI MPIEXEC CAMPAIGN WORK_DIR
set -euo pipefail
trap 'echo "failed at line $LINENO: $BASH_COMMAND" >&2; tail -n 20 "$work"/*.log >&2 2>/dev/null || true' ERR
hale=$1 hale_mpi=$2 mpiexec=$3 campaign=$4 work=$5
rm -rf "$work" && mkdir -p "$work"
mpi=("$mpiexec" --allow-run-as-root --oversubscribe -np 2 "$hale_mpi")
args=(--campaign "$campaign" --runs 12 --threads 1 --quiet)
files=(records.jsonl records.csv summary.json cdf.csv envelope.csv metrics.csv reference.json)

"$hale" mc "${args[@]}" --out "$work/openmp" >"$work/openmp.log" 2>&1
"${mpi[@]}" "${args[@]}" --out "$work/mpi" >"$work/mpi.log" 2>&1
for f in "${files[@]}"; do cmp "$work/openmp/$f" "$work/mpi/$f"; done
# Each rank ran its share of the 12 runs (header line plus 6 records).
test "$(wc -l <"$work/mpi/journal.rank0.jsonl")" -eq 7
test "$(wc -l <"$work/mpi/journal.rank1.jsonl")" -eq 7

# Resume: rank 1's journal keeps 2 of its 6 runs, the results are gone.
mkdir -p "$work/resumed"
cp "$work/mpi/journal.rank0.jsonl" "$work/resumed/"
head -3 "$work/mpi/journal.rank1.jsonl" >"$work/resumed/journal.rank1.jsonl"
"${mpi[@]}" "${args[@]}" --resume --out "$work/resumed" >"$work/resumed.log" 2>&1
grep -q "(8 resumed)" "$work/resumed.log"
for f in "${files[@]}"; do cmp "$work/openmp/$f" "$work/resumed/$f"; done

# Bad input: exit code 2 from the whole job.
set +e
"${mpi[@]}" --campaign "$campaign" --runs 0 --out "$work/bad" >/dev/null 2>"$work/bad.log"
code=$?
set -e
test "$code" -eq 2 || { echo "bad input: exit $code, expected 2" >&2; cat "$work/bad.log" >&2; exit 1; }
grep -q -- "'--runs': got '0'" "$work/bad.log"
echo "hale-mpi (2 ranks) and hale mc files identical, MPI resume identical, bad input exit 2"
