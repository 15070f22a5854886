#!/usr/bin/env bash
# Device-machine run 19 (2026-12-17; it replaces run 18's script, which never ran: every start
# was refused), on the build with the packed shading normals and the front-only lamp of the
# procedural Cornell box, each result written to $OUT as soon as it exists so that a run cut
# short still returns what it measured. (1) `render`
# with no tuning flags at hagrid's Sponza camera (1920x1080, primary), shaded twice and
# trace-only once; (2) the GPU suite's variants (device defaults, both grids, the paper's
# configuration, the floor tracer at lambda 4/8/16 and watertight, flat and bricked maps,
# trace-only); (3) the GPU correctness tests with validation (docs/bench/device-gpu-tests.sh);
# (4) the effects added one at a time; (5) the accuracy sweep, quick suite.
# Bundles as in device-run-3.sh (.bundle/gt, .bundle/gtt).
B=.bundle/gt; A=$B/assets; R=$OUT; date | tee $R/times.log
H="--scene $A/sponza_dabrovic.obj --eye -15,3,0 --target 10,5,0 --fov 60 --res 1920x1080 --no-shadows --frames 20 --out ''"
for i in 1 2; do eval bash $B/run.sh render $H 2>&1 | tail -1 | tee -a $R/render.log; done
eval bash $B/run.sh render $H --trace-only 2>&1 | tail -1 | tee -a $R/render.log
V=default,primary-default,uniform,primary-uniform,adaptive,primary-adaptive,method-uniform,primary-method-uniform
V=$V,method-adaptive,primary-method-adaptive,primary-baseline,primary-baseline-woop
V=$V,primary-baseline-lambda4,primary-baseline-lambda8,primary-baseline-lambda16
V=$V,adaptive-flat-map,adaptive-bricked-map,primary-trace-only,primary-adaptive-trace-only
timeout 200 bash $B/run.sh bench --suite gpu --assets $A --frames 10 --variants $V --json $R/suite.json > $R/suite.log 2>&1
echo "suite rc=$?" | tee -a $R/times.log; date | tee -a $R/times.log
awk '/"mrays_pixels":/{m=$2} /"mrays_total":/{t=$2} /"scene":/{sc=$2} /"view":/{vw=$2} /"width":/{w=$2} /"variant":/{v=$2} /"grid":/{g=$2} /"build_ms":/{b=$2} /"frame_ms_median":/{f=$2} /"bound_bytes":/{bb=$2} /^ *}/{if (m!="") print sc, vw, w, v, g, m, t, f, b, bb; m=""}' $R/suite.json | tr -d '",' > $R/summary.log
bash docs/bench/device-gpu-tests.sh $R/tests.log
date | tee -a $R/times.log
timeout 40 bash $B/run.sh bench --suite effects --frames 10 > $R/effects.log 2>&1
echo "effects rc=$?" | tee -a $R/times.log
timeout 100 bash $B/run.sh accuracy --suite quick --out $R/accuracy --no-plots > $R/accuracy.log 2>&1
echo "accuracy rc=$?" | tee -a $R/times.log; date | tee -a $R/times.log
cat $R/render.log; grep -E "hagrid 1920" $R/summary.log
