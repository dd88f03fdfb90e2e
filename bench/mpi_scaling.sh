#!/usr/bin/env bash
# docs/scaling.md, "measured": one process with 2 threads against mpirun -np 1 / -np 2
# (1 thread per rank) on the same 2 cores, for a geodesic-approx matrix, a k = 10
# geodesic-approx k-NN graph and an exact-geodesic matrix; output bytes compared.
# Usage: bench/mpi_scaling.sh [REPEATS]   (needs build/posegeo built with POSEGEO_MPI)
set -euo pipefail
cd "$(dirname "$0")/.."
reps="${1:-3}"
data="${POSEGEO_DATA:-../shared/data/cmu}"
cli="$PWD/build/posegeo"
out="$(mktemp -d)"
trap 'rm -rf "$out"' EXIT
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
# -np 1 with 2 threads must not be bound to one core (mpirun's default for -np ≤ 2
# is --bind-to core: both threads would share it); -np 2 with 1 thread each is.
mpi=(mpirun --oversubscribe)
s16=("$data"/subjects/16/16_*.amc.gz)
all=("$data"/subjects/*/*.amc.gz)
jobs=(
  "matrix-ga|matrix --asf $data/subjects/16/16.asf ${s16[*]} --metric geodesic-approx --fps 60"
  "knn-ga|knn --asf $data/subjects/16/16.asf ${all[*]} --metric geodesic-approx --k 10 --fps 12"
  "matrix-geo|matrix --asf $data/subjects/16/16.asf $data/subjects/16/16_15.amc.gz --metric geodesic --fps 24"
)
t() { local s e; s=$(date +%s.%N); "$@" >/dev/null 2>&1; e=$(date +%s.%N); echo "$e - $s" | bc; }
for j in "${jobs[@]}"; do
  name="${j%%|*}"; args="${j#*|}"
  sfx=""; files=(""); [[ $name == matrix* ]] && sfx=.npy
  [[ $name == knn* ]] && files=(.indices.npy .distances.npy)
  for r in $(seq "$reps"); do
    a=$(t "$cli" $args --threads 2 --out "$out/one$sfx")
    b=$(t "${mpi[@]}" -np 1 --bind-to none "$cli" $args --threads 2 --out "$out/np1$sfx")
    c=$(t "${mpi[@]}" -np 2 --bind-to core "$cli" $args --threads 1 --out "$out/np2$sfx")
    same=identical
    for f in "${files[@]}"; do
      cmp -s "$out/one$sfx$f" "$out/np1$sfx$f" && cmp -s "$out/one$sfx$f" "$out/np2$sfx$f" || same=DIFFERENT
    done
    printf '%-10s run %d: 1 process x 2 threads %6.2f s | -np 1 x 2 threads %6.2f s | -np 2 x 1 thread %6.2f s | efficiency %.2f | bytes %s | load %s\n' \
      "$name" "$r" "$a" "$b" "$c" "$(echo "$a / $c" | bc -l)" "$same" "$(cut -d' ' -f1 /proc/loadavg)"
    rm -f "$out"/*
  done
done
