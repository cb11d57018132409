#!/bin/bash
# Interleaved speed comparison of dembreak with LAMMPS and LIGGGHTS on one packing (README.md here).
#   bench/peers/compare.sh [PAIRS] [STEPS]        (defaults 5 and 2000)
# Environment: DEMBREAK (default build/dembreak), WORK (default build/peers: packing and logs),
# PARTICLES (default 20000), SEED (default 1), RANKS (MPI ranks and dembreak threads, default 2).
# Each pair runs dembreak, then LAMMPS, then LIGGGHTS (if installed) back to back, so a drift of the
# machine's speed falls on all three alike; the medians and ranges over the pairs are printed last.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
pairs=${1:-5}
steps=${2:-2000}
dembreak=$(realpath "${DEMBREAK:-build/dembreak}")
work=${WORK:-build/peers}
particles=${PARTICLES:-20000}
seed=${SEED:-1}
ranks=${RANKS:-2}
mkdir -p "$work"
cd "$work"
packing=packing_${particles}_seed${seed}.txt
if [ ! -f "$packing" ]; then
  "$dembreak" bench --write-packing "$packing" --particles "$particles" --seed "$seed" --threads "$ranks"
fi
mpi=(mpirun --allow-run-as-root --bind-to core -np "$ranks")
# Particle-steps per second of a LAMMPS-family run: N · steps / the second run's "Loop time".
peer_rate() {
  local log=$1
  awk -v n="$particles" -v s="$steps" '/^Loop time of/ {t = $4} END {if (t > 0) printf "%.4e", n * s / t}' "$log"
}
have_liggghts=0
command -v liggghts > /dev/null && have_liggghts=1
: > rates.txt
for pair in $(seq "$pairs"); do
  d=$("$dembreak" bench --packing "$packing" --steps "$steps" --threads "$ranks" --json |
      python3 -c 'import json, sys; print("%.4e" % json.load(sys.stdin)["particle_steps_per_s"])')
  "${mpi[@]}" lmp -in "$here/in.lammps" -log none -var data "$packing.lammps" -var steps "$steps" > lammps_$pair.log 2>&1
  l=$(peer_rate lammps_$pair.log)
  g=nan
  if [ "$have_liggghts" = 1 ]; then
    "${mpi[@]}" liggghts -in "$here/in.liggghts" -log none -var data "$packing.lammps" -var steps "$steps" \
      > liggghts_$pair.log 2>&1
    g=$(peer_rate liggghts_$pair.log)
  fi
  echo "$pair $d $l $g" >> rates.txt
  echo "pair $pair: dembreak $d, LAMMPS $l, LIGGGHTS $g particle-steps/s"
done
python3 - rates.txt <<'PY'
import math, statistics, sys
rows = [[float(v) for v in line.split()[1:]] for line in open(sys.argv[1]) if line.strip()]
def show(name, col):
    vals = [r[col] for r in rows]
    if any(math.isnan(v) for v in vals):
        return
    ratio = [r[0] / r[col] for r in rows]
    print(f"{name:9s} median {statistics.median(vals):.3e} particle-steps/s (range {min(vals):.3e}–{max(vals):.3e}); "
          f"dembreak / {name} median {statistics.median(ratio):.3f} (range {min(ratio):.3f}–{max(ratio):.3f})")
vals = [r[0] for r in rows]
print(f"dembreak  median {statistics.median(vals):.3e} particle-steps/s (range {min(vals):.3e}–{max(vals):.3e})")
show("LAMMPS", 1)
show("LIGGGHTS", 2)
PY
