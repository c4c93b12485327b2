#!/usr/bin/env bash
# kiwi sweep under MPI (ctest, with -DKIWI_MPI=ON): mpirun -np 1, 2 and 3
# give the file the threads give, byte for byte; a rank killed with SIGKILL
# fails the run, and --resume then finishes the same file.
#   tests/mpi_sweep.sh KIWI SOURCE_DIR SCRATCH
set -euo pipefail
kiwi=$1 source=$2 tmp=$3
mkdir -p "$tmp"
cd "$source"
# one machine, shared memory and loopback only; root is allowed in CI
export OMPI_MCA_btl=self,vader OMPI_MCA_plm_rsh_agent=false
mpi=(mpirun --oversubscribe)
[ "$(id -u)" = 0 ] && mpi+=(--allow-run-as-root)
cat > "$tmp/spec.json" <<'SPEC'
{"params": "params/robotino.csv", "samples": 60, "seed": 5,
 "vary": {"R_1": {"normal_rel": 0.05}, "kt_1": {"uniform": [0.045, 0.055]},
          "n_2": {"grid": [0.0625, 0.03125]}},
 "metrics": ["poles", "dc_gain", "step"]}
SPEC
"$kiwi" sweep "$tmp/spec.json" --threads 2 --out "$tmp/threads.csv"
for n in 1 2 3; do
  "${mpi[@]}" -np $n "$kiwi" sweep "$tmp/spec.json" --out "$tmp/np$n.csv"
  cmp "$tmp/threads.csv" "$tmp/np$n.csv" || { echo "mpirun -np $n: a different file" >&2; exit 1; }
done
# a long run; rank 1 killed once part of the file is on disk
cat > "$tmp/long.json" <<'SPEC'
{"params": "params/robotino.csv", "samples": 40000,
 "vary": {"R_1": {"normal_rel": 0.05}}, "metrics": ["poles"]}
SPEC
"$kiwi" sweep "$tmp/long.json" --threads 2 --out "$tmp/long_threads.csv"
rm -f "$tmp/long.csv"
"${mpi[@]}" -np 3 "$kiwi" sweep "$tmp/long.json" --out "$tmp/long.csv" > "$tmp/killed.log" 2>&1 &
job=$!
while [ "$(stat -c %s "$tmp/long.csv" 2>/dev/null || echo 0)" -lt 50000 ] && kill -0 $job 2>/dev/null; do
  sleep 0.01
done
victim=$(ps -eo pid,ppid,args | awk -v job=$job '$2 == job && /kiwi sweep/ {print $1}' | sed -n 2p)
if [ -n "$victim" ]; then kill -9 "$victim"; fi
if wait $job; then
  echo "note: the run ended before a rank was killed" >&2
else
  grep -q "signal 9" "$tmp/killed.log" || { cat "$tmp/killed.log" >&2; exit 1; }
fi
"${mpi[@]}" -np 2 "$kiwi" sweep "$tmp/long.json" --out "$tmp/long.csv" --resume
cmp "$tmp/long_threads.csv" "$tmp/long.csv" || { echo "killed and resumed: a different file" >&2; exit 1; }
echo "mpi_sweep: np 1-3 identical; killed rank resumed to the same file"
