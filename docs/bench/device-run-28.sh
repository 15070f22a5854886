#!/usr/bin/env bash
# Device-machine run 28 (2026-12-23): the build with the direct path for frames that cannot
# bounce (a496309): two rounds of the GPU suite at 30 frames a variant with the floor tracer,
# primary and with its shadow ray; the effects bench; `render` at hagrid's Sponza camera; the GPU
# tests with validation; the full accuracy sweep. Results in $OUT/r, packed by the caller; no
# step starts after LIMIT seconds.
LIMIT=${LIMIT:-330}
B=.bundle/gt; A=$B/assets; R=$OUT/r; mkdir -p $R; date | tee -a $R/times.log
go() { ((SECONDS < LIMIT)) && return 0; echo "skipped for time at ${SECONDS}s: $1" | tee -a $R/times.log; return 1; }
V=primary-default,default,primary-trace-only,primary-baseline,primary-baseline-lambda4,primary-baseline-lambda8
V=$V,primary-baseline-lambda16,baseline,baseline-lambda4,baseline-lambda8,baseline-lambda16,primary-adaptive-trace-only
for r in 1 2; do
  if go suite$r; then
    timeout 120 bash $B/run.sh bench --suite gpu --assets $A --frames 30 --variants $V --json $R/suite$r.json > $R/suite$r.log 2>&1
    echo "suite$r rc=$? at ${SECONDS}s" | tee -a $R/times.log
  fi
done
H="--scene $A/sponza_dabrovic.obj --eye -15,3,0 --target 10,5,0 --fov 60 --res 1920x1080 --no-shadows --frames 20 --out ''"
if go render; then
  for i in 1 2; do eval bash $B/run.sh render $H 2>&1 | tail -1 | tee -a $R/render.log; done
  eval bash $B/run.sh render $H --trace-only 2>&1 | tail -1 | tee -a $R/render.log
fi
if go effects; then
  timeout 60 bash $B/run.sh bench --suite effects --res 512x512 --frames 30 --json $R/effects.json > $R/effects.log 2>&1
  echo "effects rc=$? at ${SECONDS}s" | tee -a $R/times.log
fi
if go tests; then bash docs/bench/device-gpu-tests.sh $R/tests.log; echo "tests at ${SECONDS}s" | tee -a $R/times.log; fi
if go accuracy-full; then
  timeout 150 bash $B/run.sh accuracy --suite full --out $R/accuracy-full --no-plots > $R/accuracy-full.log 2>&1
  echo "accuracy full rc=$? at ${SECONDS}s" | tee -a $R/times.log
fi
date | tee -a $R/times.log
