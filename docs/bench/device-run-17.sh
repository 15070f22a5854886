#!/usr/bin/env bash
# Device-machine run 17 (2026-12-16): the build with the retired switches removed and the
# device policy in the engine. (1) `render` with no tuning flags at hagrid's Sponza camera
# (1920x1080, primary), twice; (2) the GPU suite: the device's defaults against the uniform and
# adaptive grids, the paper's configuration (interleaved persistent workgroups + shared-memory
# cache: method-uniform, method-adaptive) and the floor tracer (the baseline kernel at lambda
# 4/8/16, and with the watertight test), primary and primary + shadow; (3) the GPU tests with
# validation layers; (4) the accuracy sweep (full suite). Bundles as in device-run-3.sh
# (.bundle/gt, .bundle/gtt).
B=.bundle/gt; A=$B/assets; R=/tmp/run17; mkdir -p $R; date | tee $R/times.log
for i in 1 2; do
  bash $B/run.sh render --scene $A/sponza_dabrovic.obj --eye -15,3,0 --target 10,5,0 --fov 60 --res 1920x1080 \
    --no-shadows --frames 20 --out '' 2>&1 | tail -1 | tee -a $R/render.log
done
V=default,primary-default,uniform,primary-uniform,adaptive,primary-adaptive,method-uniform,primary-method-uniform
V=$V,method-adaptive,primary-method-adaptive,primary-baseline,primary-baseline-woop
V=$V,primary-baseline-lambda4,primary-baseline-lambda8,primary-baseline-lambda16
timeout 220 bash $B/run.sh bench --suite gpu --assets $A --frames 10 --variants $V --json $R/suite.json > $R/suite.log 2>&1
echo "suite rc=$?" | tee -a $R/times.log
awk '/"mrays_pixels":/{m=$2} /"mrays_total":/{t=$2} /"scene":/{sc=$2} /"view":/{vw=$2} /"width":/{w=$2} /"variant":/{v=$2} /"grid":/{g=$2} /"build_ms":/{b=$2} /"frame_ms_median":/{f=$2} /^ *}/{if (m!="") print sc, vw, w, v, g, m, t, f, b; m=""}' $R/suite.json | tr -d '",' > $R/summary.log
# What accuracy costs on this device (gridtrace accuracy; the plots need matplotlib, absent there).
timeout 150 bash $B/run.sh accuracy --suite full --out $R/accuracy --no-plots > $R/accuracy.log 2>&1
echo "accuracy rc=$?" | tee -a $R/times.log
[ -n "$GT_SKIP_TESTS" ] || bash docs/bench/device-gpu-tests.sh $R/tests.log; date | tee -a $R/times.log; touch $R/tests.log
cp $R/suite.log $R/accuracy.log $R/summary.log $R/render.log $R/tests.log $R/times.log $R/suite.json $OUT/; cp $R/accuracy/accuracy.json $R/accuracy/accuracy.md $OUT/ 2>/dev/null
cat $R/render.log; grep -E "hagrid 1920" $R/summary.log
