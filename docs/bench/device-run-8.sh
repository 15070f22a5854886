#!/usr/bin/env bash
# Device-machine run 8 (2026-12-16): three builds in alternation at hagrid's cameras (1920x1080,
# both grids, primary and primary + shadow): the earlier final shader (685222d,
# .bundle/prev), run 7's (the triangle test computing det and the t numerator before its inside
# test returns, .bundle/r7) and this build (the inside test first again, .bundle/gt); then this
# build over the GPU suite and the GPU tests with validation.
# Bundles: device-run-3.sh's, plus ../shared/tools/device-bundle .bundle/prev <685222d build>/gridtrace
# and .bundle/r7 <run-7 build>/gridtrace (same assets from .bundle/gt).
A=.bundle/gt/assets; date
for round in 1 2; do for b in prev r7 gt; do
  bash .bundle/$b/run.sh bench --suite gpu --assets $A --view hagrid --res 1920x1080 --frames 15 \
    --variants default,primary-default,adaptive,primary-adaptive --json $OUT/ab-$b-$round.json > /dev/null 2>&1
done; done
for f in $OUT/ab-*.json; do
  awk -v f=$(basename $f .json) '/"mrays_pixels":/{m=$2} /"scene":/{sc=$2} /"variant":/{v=$2} /^ *}/{if (m!="") print f, sc, v, m; m=""}' $f
done | tr -d '",' | sort -k2,3 -k1,1 > $OUT/ab.log; cat $OUT/ab.log
date
bash .bundle/gt/run.sh bench --suite gpu --assets $A --frames 10 --variants default,primary-default,adaptive,primary-adaptive,primary-baseline,primary-baseline-woop --json $OUT/final.json > $OUT/final.log 2>&1; echo "final rc=$?"; date
bash docs/bench/device-gpu-tests.sh $OUT/tests.log
tar czf $OUT/ab-json.tar.gz -C $OUT $(cd $OUT && ls ab-*.json) && rm $OUT/ab-*.json; date
