#!/usr/bin/env bash
# The main job: the default scene (lock exchange, VOF-LES, 400 x 40 cells) on 2 ranks, then its plots.
#   scripts/run.sh [extra dcflow options...]      e.g. scripts/run.sh -ppe_pc_type gamg -les_nx 800 -les_ny 80
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
out=out/lock_exchange-les
mpiexec -q --oversubscribe -n 2 build/dcflow \
  -options_file petsc_options/scenes/lock_exchange.opts \
  -options_file petsc_options/methods/les.opts \
  -output_every 1 -output_dir "$out" -output_overwrite "$@"
/usr/bin/python3 scripts/plot.py "$out" --froude 0.5 --froude 0.45
echo "run: results in $out (summary.json, diagnostics.csv, snapshots.xmf for ParaView, *.png)"
