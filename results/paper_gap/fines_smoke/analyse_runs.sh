#!/bin/bash
# copy each export (only its files) and analyse it with the same cmc (3.4 cm) and the PSD
set -e
cd /work/main
dst=runs/fines_study
mkdir -p $dst
for src in runs/frozen_s23/runs/paper_gap_smoke_both/runs/baseline-sample?-seed? runs/frozen_689285b/runs/fines_smoke/*_f100; do
  [ -f $src/spheres.txt ] || continue
  name=$(basename $src)
  [ -f $dst/$name/analysis/analysis.json ] && continue
  mkdir -p $dst/$name
  cp $src/spheres.txt $src/meta.yaml $src/contacts.csv $src/wall_contacts.csv $dst/$name/
  .venv/bin/scoria analyze $dst/$name --cmc-edge-m 0.034 --points 2e5 --psd-points 1e5 --no-figures --no-sensitivity --quiet --out $dst/$name/analysis
done
