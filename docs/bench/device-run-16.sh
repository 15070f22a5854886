#!/usr/bin/env bash
# Device-machine run 16 (2026-12-16): the final build (axis branch removed again)
# as a user gets it: `render` with no grid or tuning flags at hagrid's Sponza camera (1920x1080,
# primary, three times), the GPU suite's default configurations, the GPU tests with validation.
# Bundles as in device-run-3.sh (.bundle/gt, .bundle/gtt).
B=.bundle/gt; A=$B/assets; R=/tmp/run16; mkdir -p $R; date | tee $R/times.log
for i in 1 2 3; do
  bash $B/run.sh render --scene $A/sponza_dabrovic.obj --eye -15,3,0 --target 10,5,0 --fov 60 --res 1920x1080 \
    --no-shadows --frames 20 --out '' 2>&1 | tail -1 | tee -a $R/render.log
done
bash $B/run.sh bench --suite gpu --assets $A --frames 10 \
  --variants default,primary-default,adaptive,primary-adaptive,primary-baseline --json $R/suite.json > $R/suite.log 2>&1
echo "suite rc=$?" | tee -a $R/times.log
awk '/"mrays_pixels":/{m=$2} /"mrays_total":/{t=$2} /"scene":/{sc=$2} /"view":/{vw=$2} /"width":/{w=$2} /"variant":/{v=$2} /"build_ms":/{b=$2} /"frame_ms_median":/{f=$2} /^ *}/{if (m!="") print sc, vw, w, v, m, t, f, b; m=""}' $R/suite.json | tr -d '",' > $R/summary.log
bash docs/bench/device-gpu-tests.sh $R/tests.log; date | tee -a $R/times.log
cp $R/summary.log $R/render.log $R/tests.log $R/times.log $OUT/; tar czf $OUT/run16.tar.gz -C $R .
cat $R/render.log; grep -E "hagrid 1920" $R/summary.log
