#!/usr/bin/env bash
# Device-machine run 24 (2026-12-23): the final measurement of the day's build on the H100 (the
# light visit at the end of each path-loop iteration, no inline triangle copies on GPUs, the
# camera ray out of the ray stack): `render` at hagrid's Sponza camera (shaded twice,
# trace-only once), the GPU tests with validation, the full accuracy sweep and the GPU suite's
# core variants. Results in $OUT/r, packed by the caller; no step starts after LIMIT seconds.
LIMIT=${LIMIT:-300}
B=.bundle/gt; A=$B/assets; R=$OUT/r; mkdir -p $R; date | tee -a $R/times.log
go() { ((SECONDS < LIMIT)) && return 0; echo "skipped for time at ${SECONDS}s: $1" | tee -a $R/times.log; return 1; }
summary() {
  awk '/"mrays_pixels":/{m=$2} /"mrays_total":/{t=$2} /"scene":/{sc=$2} /"view":/{vw=$2} /"width":/{w=$2} /"variant":/{v=$2} /"grid":/{g=$2} /"build_ms":/{b=$2} /"frame_ms_median":/{f=$2} /"bound_bytes":/{bb=$2} /^ *}/{if (m!="") print sc, vw, w, v, g, m, t, f, b, bb; m=""}' $1 | tr -d '",'
}
H="--scene $A/sponza_dabrovic.obj --eye -15,3,0 --target 10,5,0 --fov 60 --res 1920x1080 --no-shadows --frames 20 --out ''"
for i in 1 2; do eval bash $B/run.sh render $H 2>&1 | tail -1 | tee -a $R/render.log; done
eval bash $B/run.sh render $H --trace-only 2>&1 | tail -1 | tee -a $R/render.log
if go tests; then bash docs/bench/device-gpu-tests.sh $R/tests.log; echo "tests at ${SECONDS}s" | tee -a $R/times.log; fi
V=default,primary-default,uniform,primary-uniform,adaptive,primary-adaptive
V=$V,method-uniform,primary-method-uniform,method-adaptive,primary-method-adaptive,primary-baseline,primary-baseline-woop
V=$V,primary-baseline-lambda4,primary-baseline-lambda8,primary-baseline-lambda16,primary-trace-only,primary-adaptive-trace-only
if go suite; then
  timeout 120 bash $B/run.sh bench --suite gpu --assets $A --frames 10 --variants $V --json $R/suite.json > $R/suite.log 2>&1
  echo "suite rc=$? at ${SECONDS}s" | tee -a $R/times.log; summary $R/suite.json > $R/summary.log
fi
if go accuracy-full; then
  timeout 150 bash $B/run.sh accuracy --suite full --out $R/accuracy-full --no-plots > $R/accuracy-full.log 2>&1
  echo "accuracy full rc=$? at ${SECONDS}s" | tee -a $R/times.log
fi
date | tee -a $R/times.log
