#!/usr/bin/env bash
# Device-machine run 14 (2026-12-16): adaptive voxel expansion with the
# monotone step (the fix of run 13's bouncing walks) over the whole GPU suite, adaptive grid,
# primary and primary + shadow: --expand 0 first and last, 8, 16 (the default), 32; then three
# rounds at hagrid's Sponza camera (1920x1080, primary) of this build's defaults (adaptive
# expanded, uniform) and the baseline kernel; then the GPU tests with validation. One tarball
# back ($OUT/run14.tar.gz) plus summaries. Bundles as in device-run-3.sh (.bundle/gt, .bundle/gtt).
B=.bundle/gt; A=$B/assets; R=/tmp/run14; mkdir -p $R; date | tee $R/times.log
for e in 0 8 16 32 0b; do
  bash $B/run.sh bench --suite gpu --assets $A --frames 10 --grid adaptive --expand ${e%b} \
    --variants adaptive,primary-adaptive --json $R/e$e.json > $R/e$e.log 2>&1
  echo "expand=$e rc=$?" | tee -a $R/times.log
done
for round in 1 2 3; do
  bash $B/run.sh bench --suite gpu --assets $A --only sponza --view hagrid --res 1920x1080 --frames 20 \
    --variants primary-default,primary-adaptive,primary-baseline --json $R/sponza-$round.json > $R/sponza-$round.log 2>&1
done
for f in $R/e*.json $R/sponza-*.json; do
  awk -v f=$(basename $f .json) '/"mrays_pixels":/{m=$2} /"scene":/{sc=$2} /"view":/{vw=$2} /"width":/{w=$2} /"variant":/{v=$2} /"build_ms":/{b=$2} /"primary_hits":/{h=$2} /"cells_per_ray":/{c=$2} /^ *}/{if (m!="") print f, sc, vw, w, v, m, b, h, c; m=""}' $f
done | tr -d '",' > $R/summary.log
date | tee -a $R/times.log
bash docs/bench/device-gpu-tests.sh $R/tests.log; date | tee -a $R/times.log
cp $R/summary.log $R/times.log $R/tests.log $OUT/; tar czf $OUT/run14.tar.gz -C $R .
awk '/^e/{key=$2" "$3" "$4" "$5; v[$1" "key]=$6; h[$1" "key]=$8; keys[key]=1} END {for (k in keys) print k, v["e0 "k], v["e8 "k], v["e16 "k], v["e32 "k], v["e0b "k], "hits", h["e0 "k], h["e16 "k]}' $R/summary.log | sort
grep sponza- $R/summary.log | sort -k5,5
