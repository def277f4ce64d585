#!/usr/bin/env bash
# Whether two cspace binaries build the same roadmaps: `cspace plan --save-roadmap` on
# seed-relative and clutter7, seeds 1-3, 1 and 2 threads, the saved files' content (nodes,
# edges in order, components, draws, checks) compared. Run from the workspace root:
#   [N=5000] benches/same_roadmaps.sh /tmp/cspace.main target/release/cspace
set -u
A=$1; B=$2
d=$(mktemp -d)
for scene in scenes/seed-relative.toml scenes/clutter7.toml; do
 for seed in 1 2 3; do
  for t in 1 2; do
   for bin in A B; do
    eval exe=\$$bin
    $exe plan $scene --planner prm --samples ${N:-2000} --seed $seed --edges discrete --threads $t --save-roadmap $d/$bin.json --out $d/out-$bin >/dev/null 2>&1 || echo "($bin failed on $scene seed $seed: exit $?)"
   done
   python3 - "$d/A.json" "$d/B.json" "$scene" $seed $t <<'PY'
import json,sys
def load(p):
    j=json.load(open(p))
    return j
a,b=load(sys.argv[1]),load(sys.argv[2])
def strip(j):
    if isinstance(j,dict):
        return {k:strip(v) for k,v in j.items() if k not in ("build_ms","checksum","sha256","stats")}
    if isinstance(j,list): return [strip(x) for x in j]
    return j
same = strip(a)==strip(b)
print(sys.argv[3], "seed", sys.argv[4], "threads", sys.argv[5], "identical" if same else "DIFFERENT")
PY
  done
 done
done
