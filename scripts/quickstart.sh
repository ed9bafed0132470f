#!/usr/bin/env bash
# Quick-start command 1: installs what is missing, builds, and runs the main job on the shipped
# HALE data: the takeoff study of the reference paper (hale study, docs/study.md). A study that
# was interrupted continues where it stopped; a finished one is kept and run again into a new
# folder. Progress goes to the terminal; the report is results/takeoff-study*/report.md.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
scripts/build.sh build
out=results/takeoff-study
resume=()
if [ -f "$out/study.json" ]; then
  if grep -q '"state": "finished"' "$out/study.json"; then
    out="results/takeoff-study-$(date +%Y%m%d-%H%M%S)"
  else
    resume=(--resume)
  fi
fi
status=0
./build/bin/hale study --config data/studies/takeoff.yaml --out "$out" "${resume[@]}" || status=$?
echo "report: $out/report.md (figures in $out/figures)"
exit "$status"
