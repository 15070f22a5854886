#!/usr/bin/env bash
# Device-machine run 22 (2026-12-23): the GPU defaults chosen from run 21 (no inline triangle
# copies on GPUs, the camera ray kept out of the ray-stack arrays), measured as run 21 measured
# the old ones. One call of at most 10 minutes; every result lands in $OUT/r, packed into
# $OUT/run22.tar.gz at the end (the device tool returns a few files only), and no step starts
# after LIMIT seconds (default 420):
# (1) `render` with no tuning flags at hagrid's Sponza camera (1920x1080, primary), shaded twice
#     and trace-only once;
# (2) the accuracy sweep, full suite;
# (3) the GPU correctness tests with validation (docs/bench/device-gpu-tests.sh);
# (4) the GPU suite's core variants and inline-flip, two rounds, then the tuning variants;
# (5) the effects bench and the accuracy sweep's quick suite;
# (6) large scenes: a million random triangles (the uniform grid, the default there) and 145
#     bunnies (10.07 M triangles) on both grids.
# Bundles as in device-run-3.sh (.bundle/gt, .bundle/gtt), plus
# `python3 docs/bench/bunnies.py > .bundle/gt/assets/bunnies.json`.
LIMIT=${LIMIT:-420}
B=.bundle/gt; A=$B/assets; R=$OUT/r; mkdir -p $R; date | tee -a $R/times.log
go() { ((SECONDS < LIMIT)) && return 0; echo "skipped for time at ${SECONDS}s: $1" | tee -a $R/times.log; return 1; }
summary() {
  awk '/"mrays_pixels":/{m=$2} /"mrays_total":/{t=$2} /"scene":/{sc=$2} /"view":/{vw=$2} /"width":/{w=$2} /"variant":/{v=$2} /"grid":/{g=$2} /"build_ms":/{b=$2} /"frame_ms_median":/{f=$2} /"bound_bytes":/{bb=$2} /^ *}/{if (m!="") print sc, vw, w, v, g, m, t, f, b, bb; m=""}' $1 | tr -d '",'
}
H="--scene $A/sponza_dabrovic.obj --eye -15,3,0 --target 10,5,0 --fov 60 --res 1920x1080 --no-shadows --frames 20 --out ''"
for i in 1 2; do eval bash $B/run.sh render $H 2>&1 | tail -1 | tee -a $R/render.log; done
eval bash $B/run.sh render $H --trace-only 2>&1 | tail -1 | tee -a $R/render.log
if go accuracy-full; then
  timeout 200 bash $B/run.sh accuracy --suite full --out $R/accuracy-full --no-plots > $R/accuracy-full.log 2>&1
  echo "accuracy full rc=$? at ${SECONDS}s" | tee -a $R/times.log
fi
if go tests; then bash docs/bench/device-gpu-tests.sh $R/tests.log; echo "tests at ${SECONDS}s" | tee -a $R/times.log; fi
V=default,primary-default,inline-flip,primary-inline-flip,uniform,primary-uniform,adaptive,primary-adaptive
V=$V,method-uniform,primary-method-uniform,method-adaptive,primary-method-adaptive,primary-baseline,primary-baseline-woop
V=$V,primary-baseline-lambda4,primary-baseline-lambda8,primary-baseline-lambda16
V=$V,adaptive-bricked-map,primary-adaptive-bricked-map,primary-trace-only,primary-adaptive-trace-only
for i in 1 2; do
  go suite-$i || continue
  timeout 120 bash $B/run.sh bench --suite gpu --assets $A --frames 10 --variants $V --json $R/suite-$i.json > $R/suite-$i.log 2>&1
  echo "suite $i rc=$? at ${SECONDS}s" | tee -a $R/times.log
  summary $R/suite-$i.json > $R/summary-$i.log; grep -E "sponza.* hagrid 1920 primary-(default|inline-flip|baseline-lambda4|trace-only) " $R/summary-$i.log
done
W=schedule-flip,primary-schedule-flip,shared-flip,primary-shared-flip
W=$W,uniform-radii-flip,primary-uniform-radii-flip,adaptive-tree,primary-adaptive-tree
W=$W,adaptive-refine-flip,primary-adaptive-refine-flip,primary-uniform-lambda4,primary-uniform-lambda8,primary-uniform-lambda16
if go tuning; then
  timeout 100 bash $B/run.sh bench --suite gpu --assets $A --frames 10 --variants $W --json $R/tuning.json > $R/tuning.log 2>&1
  echo "tuning rc=$? at ${SECONDS}s" | tee -a $R/times.log; summary $R/tuning.json > $R/tuning-summary.log
fi
if go effects; then
  timeout 60 bash $B/run.sh bench --suite effects --frames 10 > $R/effects.log 2>&1
  echo "effects rc=$? at ${SECONDS}s" | tee -a $R/times.log
fi
if go accuracy-quick; then
  timeout 60 bash $B/run.sh accuracy --suite quick --out $R/accuracy-quick --no-plots > $R/accuracy-quick.log 2>&1
  echo "accuracy quick rc=$? at ${SECONDS}s" | tee -a $R/times.log
fi
if go large-random; then
  timeout 60 bash $B/run.sh render --scene random:1000000 --res 1920x1080 --frames 5 --out '' --stats > $R/large-random.log 2>&1
  echo "random:1000000 rc=$?" | tee -a $R/times.log; tail -1 $R/large-random.log
fi
for g in adaptive uniform; do
  go large-bunnies-$g || continue
  timeout 60 bash $B/run.sh render --scene $A/bunnies.json --grid $g --res 1920x1080 --frames 5 --out '' --stats > $R/large-bunnies-$g.log 2>&1
  echo "bunnies $g rc=$?" | tee -a $R/times.log; tail -1 $R/large-bunnies-$g.log
done
date | tee -a $R/times.log
