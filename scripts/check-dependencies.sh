#!/usr/bin/env bash
# Fails if a module includes a header of a module it may not depend on (docs/architecture.md).
set -euo pipefail
root=${1:-$(dirname "$0")/..}
declare -A allowed=(
  [common]="common"
  [models]="common models"
  [fcs]="common fcs"
  [sim]="common models fcs sim"
  [iqc]="common iqc"
  [linearize]="common models fcs sim iqc linearize"
  [montecarlo]="common models fcs sim montecarlo"
  [worstcase]="common models fcs sim iqc worstcase"
)
status=0
for module in "${!allowed[@]}"; do
  [ -d "$root/$module" ] || continue
  while IFS= read -r hit; do
    file=${hit%%:*}
    dep=$(sed -E 's/.*#include "([a-z_]+)\/.*/\1/' <<<"$hit")
    if [[ " ${allowed[$module]} " != *" $dep "* ]]; then
      echo "dependency violation: $file includes $dep/ (module $module may use: ${allowed[$module]})"
      status=1
    fi
  done < <(grep -rHE '^#include "[a-z_]+/' "$root/$module" --include='*.hpp' --include='*.cpp' || true)
done
[ $status -eq 0 ] && echo "module dependencies: one-way, ok"
exit $status
