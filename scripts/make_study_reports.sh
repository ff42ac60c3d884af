#!/usr/bin/env bash
# The case-study reports in docs/study/<chapter>/ (report.md, study.json, comparison.png),
# made by `powderbench study <chapter> --quick --replicates 3`; the runs themselves stay in
# build/study_<chapter>/. Usage: bash scripts/make_study_reports.sh [ch4 ch5 ch6]
set -euo pipefail
cd "$(dirname "$0")/.."
PB=${PB:-build/app/powderbench}
for chapter in "${@:-ch4 ch5 ch6 ch6_ep}"; do
  for c in $chapter; do
    "$PB" study "$c" --quick --replicates 3 --no-progress -o "build/study_$c"
    mkdir -p "docs/study/$c"
    cp "build/study_$c/report.md" "build/study_$c/study.json" "build/study_$c/comparison.png" "docs/study/$c/"
  done
done
