#!/bin/bash
# One sitting: alternating rhizo and LAMMPS (granular), REPS runs each, per scene and thread count.
# Output: results_sitting.tsv: code scene threads rep wall_s particle_steps_per_s
# RHIZO_BASE=/path/to/an/older/rhizo-bench-scene adds a run of it before each rhizo run (code
# "rhizo-base"), to compare a change with its baseline in the same alternation.
cd /tmp/peers
RHIZO=${RHIZO:-/tmp/rhizo-bench-final}
RHIZO_BASE=${RHIZO_BASE:-}
REPS=${REPS:-3}
OUT=${OUT:-/tmp/peers/results_sitting.tsv}
CONFIGS=${CONFIGS:-"dense3d_20k:5000:3d dense2d_20k:10000:2d"}
THREADS=${THREADS:-"1 2"}
for cfg in $CONFIGS; do
  IFS=: read scene steps kind <<< "$cfg"
  half=$((steps / 2))
  for t in $THREADS; do
    for rep in $(seq 1 $REPS); do
      echo "# load $(cat /proc/loadavg)" >> $OUT
      if [ -n "$RHIZO_BASE" ]; then
        j=$($RHIZO_BASE --scene scenes/$scene.data --steps $steps --threads $t)
        w=$(echo "$j" | sed 's/.*"wall_s": \([0-9.e+-]*\).*/\1/')
        echo "$j" >> /tmp/peers/rhizo_base_runs.jsonl
        echo -e "rhizo-base\t$scene\t$t\t$rep\t$w\t$(python3 -c "print(20000*$steps/$w)")" >> $OUT
      fi
      j=$($RHIZO --scene scenes/$scene.data --steps $steps --threads $t --dump /tmp/peers/final_rhizo_${scene}_t$t.txt)
      w=$(echo "$j" | sed 's/.*"wall_s": \([0-9.e+-]*\).*/\1/')
      echo "$j" >> /tmp/peers/rhizo_runs.jsonl
      echo -e "rhizo\t$scene\t$t\t$rep\t$w\t$(python3 -c "print(20000*$steps/$w)")" >> $OUT
      log=/tmp/peers/lmp_${scene}_t${t}_r$rep.log
      if [ $t = 1 ]; then L="lmp"; else L="mpirun --allow-run-as-root -np $t lmp"; fi
      (cd lammps && $L -in in.settle$kind -var data ../scenes/$scene.data -var nhalf $half \
         -var out /tmp/peers/final_lammps_${scene}_t$t.dump -log $log -screen none)
      w=$(grep "Loop time" $log | awk '{s+=$4} END {print s}')
      echo -e "lammps\t$scene\t$t\t$rep\t$w\t$(python3 -c "print(20000*$steps/$w)")" >> $OUT
      if [ $kind = 3d ] && [ -n "$LIGGGHTS" ]; then
        log=/tmp/peers/lig_${scene}_t${t}_r$rep.log
        if [ $t = 1 ]; then L="liggghts"; else L="mpirun --allow-run-as-root -np $t liggghts"; fi
        (cd liggghts && $L -in in.settle3d -var data ../scenes/$scene.data -var nhalf $half \
           -var out /tmp/peers/final_liggghts_${scene}_t$t.dump -log $log -screen none)
        w=$(grep "Loop time" $log | head -2 | awk '{s+=$4} END {print s}')
        echo -e "liggghts\t$scene\t$t\t$rep\t$w\t$(python3 -c "print(20000*$steps/$w)")" >> $OUT
      fi
    done
  done
done
