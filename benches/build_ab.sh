#!/usr/bin/env bash
# Interleaved A/B of build_timing binaries (e.g. a copy of main's and a branch's
# target/release/examples/build_timing): per round and binary, the CPU time per build (perf's
# task-clock, steadier than wall time on a loaded machine) and the best and median wall time.
# Needs perf. Usage: [THREADS=t] benches/build_ab.sh PROBLEM N REPS ROUNDS binA binB ...
#   benches/build_ab.sh clutter7 5000 5 3 /tmp/build_timing.main target/release/examples/build_timing
prob=$1; n=$2; reps=$3; rounds=$4; shift 4
for r in $(seq $rounds); do
  for b in "$@"; do
    out=$(RAYON_NUM_THREADS=${THREADS:-1} perf stat -x, -e task-clock "$b" $prob $n discrete $reps 2>&1 >/tmp/ab.out)
    tc=$(echo "$out" | grep task-clock | cut -d, -f1)
    best=$(grep -o ": [0-9.]* ms" /tmp/ab.out | grep -o "[0-9.]*" | sort -n | head -1)
    med=$(grep -o ": [0-9.]* ms" /tmp/ab.out | grep -o "[0-9.]*" | sort -n | awk '{a[NR]=$1} END {print a[int((NR+1)/2)]}')
    echo "$(basename $b) $prob: cpu/build $(python3 -c "print(round($tc/$reps,1))") ms, wall best $best median $med ms"
  done
done
