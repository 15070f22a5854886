#!/usr/bin/env bash
# Device-machine run 12 (2026-12-16): the adaptive grid's K over the whole GPU
# suite (primary and primary + shadow), this build's other defaults; K = 6 (the default) run
# first and last to see the machine's drift. One tarball back ($OUT/run12.tar.gz) plus a summary.
# Bundles as in device-run-3.sh (.bundle/gt).
B=.bundle/gt; A=$B/assets; R=/tmp/run12; mkdir -p $R; date | tee $R/times.log
for k in 6 3 4 5 6b; do
  bash $B/run.sh bench --suite gpu --assets $A --frames 10 --grid adaptive --max-per-voxel ${k%b} \
    --variants adaptive,primary-adaptive --json $R/k$k.json > $R/k$k.log 2>&1
  echo "K=$k rc=$?" | tee -a $R/times.log
done
for f in $R/k*.json; do
  awk -v f=$(basename $f .json) '/"mrays_pixels":/{m=$2} /"scene":/{sc=$2} /"view":/{vw=$2} /"width":/{w=$2} /"variant":/{v=$2} /"build_ms":/{b=$2} /^ *}/{if (m!="") print f, sc, vw, w, v, m, b; m=""}' $f
done | tr -d '",' > $R/summary.log
date | tee -a $R/times.log; cp $R/summary.log $R/times.log $OUT/; tar czf $OUT/run12.tar.gz -C $R .
awk '{key=$2" "$3" "$4" "$5; v[$1" "key]=$6; keys[key]=1} END {for (k in keys) print k, v["k6 "k], v["k3 "k], v["k4 "k], v["k5 "k], v["k6b "k]}' $R/summary.log | sort
