#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# Parameter sweep behind the README's choice of defaults: mean A, F1 at 0.5 s and frame accuracy over
# the CMU trials 86_01 + 86_09, and A / F1 on the project's synthetic sample, for each combination.
# Usage: scripts/sweep.sh [CLI] -- with SIGMAS, NEIGHBOURS, MODES, MINS as space-separated lists.
set -euo pipefail
cli=${1:-build/apps/mocapseg-cli}
cmu=${CMU:-../shared/data/cmu86}
sigmas=${SIGMAS:-"25 50 75"}
neighbours=${NEIGHBOURS:-"10 20"}
modes=${MODES:-"9"}
mins=${MINS:-"20"}
summary() {
  python3 -c "import json,sys; m=json.load(sys.stdin)['mean']; print('%.4f %.3f %s' % (m['A'], m['tolerant']['f1'], '-' if m['frame_accuracy'] is None else '%.3f' % m['frame_accuracy']), end='')"
}
printf '%-6s %-4s %-5s %-4s | %-22s | %s\n' sigma K mode min "cmu A F1 frameacc" "synthetic A F1"
for s in $sigmas; do for k in $neighbours; do for w in $modes; do for n in $mins; do
  opts=(--method paper --sigma "$s" --neighbours "$k" --mode-window "$w" --min-segment "$n")
  cmu_row=$("$cli" eval --format json "${opts[@]}" --truth "$cmu/truth/barbic2004.tsv" --truth "$cmu/truth/aca_labels.tsv" \
              "$cmu/86_01.amc" "$cmu/86_09.amc" | summary)
  synth_row=$("$cli" eval --format json "${opts[@]}" --truth data/sample_truth.tsv data/sample.amc | summary)
  printf '%-6s %-4s %-5s %-4s | %-22s | %s\n' "$s" "$k" "$w" "$n" "$cmu_row" "$synth_row"
done; done; done; done
