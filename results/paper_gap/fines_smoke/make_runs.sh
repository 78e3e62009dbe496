#!/bin/bash
# issue 18: one sample on smoke with the fines kept down to 2.36 mm (smoke cuts at 6.3 mm), seeds given.
# The final stage ends once the skeleton (>= 2 contacts) is at rest and every grain is below 100 x
# the criterion's kinetic energy: with F = 3 and the plain criterion, contactless fines kept hopping
# at ~0.1 m/s (Ek ratio 8e-5 - 3e-4, the skeleton at rest) for up to ~230,000 final-stage steps.
# A run that reached its final stage with F = 3 is forked from its start (the same deposit and unloading).
s=$1; shift
SETS="--set specimen.truncate_below_mm=2.36 --set equilibrium.max_steps=1500000 --set run.checkpoint_interval_s=120"
cd /work/main/runs/frozen_689285b && mkdir -p runs/fines_smoke
for seed in "$@"; do
  src=runs/fines_smoke/${s}_cut236_seed${seed}
  out=${src}_f100
  [ -f $out/spheres.txt ] && continue
  if [ -d $src/.stage_final ] && [ ! -d $out ]; then
    /usr/bin/python3 yade_scripts/launch.py specimen --sample $s --profile smoke --seed $seed $SETS \
       --set numerics.final_rattler_ke_factor=100 --fork $src --out $out >> runs/fines_f100_${s}_${seed}.log 2>&1
  else
    /usr/bin/python3 yade_scripts/launch.py specimen --sample $s --profile smoke --seed $seed $SETS \
       --set numerics.final_rattler_ke_factor=100 --out $out >> runs/fines_f100_${s}_${seed}.log 2>&1
  fi
done
