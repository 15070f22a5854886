#!/usr/bin/env bash
# Device-machine run 26 (2026-12-23): the lights added at the hit and the camera-ray-only path
# (build 182f033, "new") against the build before them (e7fe467, "old", .bundle/gt/run-old.sh),
# two alternating rounds of the GPU suite at 30 frames a variant; the new build's rounds also
# time the floor tracer, primary and with its shadow ray, for the defaults-against-the-floor
# table. Then the GPU tests with validation and `render` at hagrid's Sponza camera. Results in
# $OUT/r, packed by the caller; no step starts after LIMIT seconds.
LIMIT=${LIMIT:-420}
B=.bundle/gt; A=$B/assets; R=$OUT/r; mkdir -p $R; date | tee -a $R/times.log
go() { ((SECONDS < LIMIT)) && return 0; echo "skipped for time at ${SECONDS}s: $1" | tee -a $R/times.log; return 1; }
NEW=primary-default,default,primary-trace-only,primary-baseline,primary-baseline-lambda4,primary-baseline-lambda8
NEW=$NEW,primary-baseline-lambda16,baseline,baseline-lambda4,baseline-lambda8,baseline-lambda16
OLD=primary-default,default,primary-trace-only
for r in 1 2; do
  if go new$r; then
    timeout 120 bash $B/run.sh bench --suite gpu --assets $A --frames 30 --variants $NEW --json $R/suite-new$r.json > $R/suite-new$r.log 2>&1
    echo "new$r rc=$? at ${SECONDS}s" | tee -a $R/times.log
  fi
  if go old$r; then
    timeout 90 bash $B/run-old.sh bench --suite gpu --assets $A --frames 30 --variants $OLD --json $R/suite-old$r.json > $R/suite-old$r.log 2>&1
    echo "old$r rc=$? at ${SECONDS}s" | tee -a $R/times.log
  fi
done
if go tests; then bash docs/bench/device-gpu-tests.sh $R/tests.log; echo "tests at ${SECONDS}s" | tee -a $R/times.log; fi
H="--scene $A/sponza_dabrovic.obj --eye -15,3,0 --target 10,5,0 --fov 60 --res 1920x1080 --no-shadows --frames 20 --out ''"
if go render; then
  for i in 1 2; do eval bash $B/run.sh render $H 2>&1 | tail -1 | tee -a $R/render.log; done
  eval bash $B/run.sh render $H --trace-only 2>&1 | tail -1 | tee -a $R/render.log
fi
date | tee -a $R/times.log
