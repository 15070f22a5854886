#!/usr/bin/env bash
# Device-machine run 15 (2026-12-16): this build's defaults as a user gets them:
# `render` with no grid or tuning flags at hagrid's Sponza camera (1920x1080, primary, three
# times; and with shadow rays), the GPU suite's default configurations of both grids with the
# baseline kernel, and the GPU tests with validation. One tarball back plus summaries.
# Bundles as in device-run-3.sh (.bundle/gt, .bundle/gtt).
B=.bundle/gt; A=$B/assets; R=/tmp/run15; mkdir -p $R; date | tee $R/times.log
for i in 1 2 3; do
  bash $B/run.sh render --scene $A/sponza_dabrovic.obj --eye -15,3,0 --target 10,5,0 --fov 60 --res 1920x1080 \
    --no-shadows --frames 20 --out '' 2>&1 | tail -1 | tee -a $R/render.log
done
bash $B/run.sh render --scene $A/sponza_dabrovic.obj --eye -15,3,0 --target 10,5,0 --fov 60 --res 1920x1080 \
  --frames 20 --out $R/sponza-hagrid.png > $R/render-shadows.log 2>&1; tail -1 $R/render-shadows.log | tee -a $R/render.log
bash $B/run.sh bench --suite gpu --assets $A --frames 10 \
  --variants default,primary-default,adaptive,primary-adaptive,primary-baseline,primary-baseline-woop --json $R/suite.json > $R/suite.log 2>&1
echo "suite rc=$?" | tee -a $R/times.log
awk '/"mrays_pixels":/{m=$2} /"mrays_total":/{t=$2} /"scene":/{sc=$2} /"view":/{vw=$2} /"width":/{w=$2} /"variant":/{v=$2} /"build_ms":/{b=$2} /"frame_ms_median":/{f=$2} /^ *}/{if (m!="") print sc, vw, w, v, m, t, f, b; m=""}' $R/suite.json | tr -d '",' > $R/summary.log
date | tee -a $R/times.log
bash docs/bench/device-gpu-tests.sh $R/tests.log; date | tee -a $R/times.log
cp $R/summary.log $R/render.log $R/tests.log $R/times.log $OUT/; tar czf $OUT/run15.tar.gz -C $R .
cat $R/render.log; cat $R/summary.log
