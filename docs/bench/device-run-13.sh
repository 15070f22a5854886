#!/usr/bin/env bash
# (Ran on the build of commit 45359b5 plus the first expansion, before the monotone step: walks could bounce between overlapping walk boxes; see run 14.)
# Device-machine run 13 (2026-12-16): adaptive voxel expansion (--expand N: each
# voxel's walk box grown by up to N layers per face over neighbours listing only its triangles)
# over the whole GPU suite, adaptive grid, primary and primary + shadow: N = 0 (off) first and
# last, 4, 8, 16, 32. One tarball back ($OUT/run13.tar.gz) plus a summary.
# Bundles as in device-run-3.sh (.bundle/gt).
B=.bundle/gt; A=$B/assets; R=/tmp/run13; mkdir -p $R; date | tee $R/times.log
for e in 0 4 8 16 32 0b; do
  bash $B/run.sh bench --suite gpu --assets $A --frames 10 --grid adaptive --expand ${e%b} \
    --variants adaptive,primary-adaptive --json $R/e$e.json > $R/e$e.log 2>&1
  echo "expand=$e rc=$?" | tee -a $R/times.log
done
for f in $R/e*.json; do
  awk -v f=$(basename $f .json) '/"mrays_pixels":/{m=$2} /"scene":/{sc=$2} /"view":/{vw=$2} /"width":/{w=$2} /"variant":/{v=$2} /"build_ms":/{b=$2} /^ *}/{if (m!="") print f, sc, vw, w, v, m, b; m=""}' $f
done | tr -d '",' > $R/summary.log
date | tee -a $R/times.log; cp $R/summary.log $R/times.log $OUT/; tar czf $OUT/run13.tar.gz -C $R .
awk '{key=$2" "$3" "$4" "$5; v[$1" "key]=$6; keys[key]=1} END {for (k in keys) print k, v["e0 "k], v["e4 "k], v["e8 "k], v["e16 "k], v["e32 "k], v["e0b "k]}' $R/summary.log | sort
