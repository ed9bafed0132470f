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
  [python]="common models fcs sim iqc linearize montecarlo worstcase cli python"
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
# The Python module binds the libraries, never the CLI: of cli/ only what the verbs share with it
# (the hale_app library: cli/app/, cli/study/, the campaign binding and the search space).
if [ -d "$root/python" ]; then
  while IFS= read -r hit; do
    echo "dependency violation: ${hit%%:*} includes a header of the hale CLI (python may use cli/app/, cli/study/, cli/takeoff_binding.hpp, cli/search_space.hpp)"
    status=1
  done < <(grep -rHE '^#include "cli/' "$root/python" --include='*.hpp' --include='*.cpp' |
           grep -vE '#include "cli/(app/|study/|takeoff_binding\.hpp|search_space\.hpp)' || true)
fi
[ $status -eq 0 ] && echo "module dependencies: one-way, ok"
exit $status
