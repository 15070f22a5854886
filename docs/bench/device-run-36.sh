#!/usr/bin/env bash
# Device-machine run 36 (2026-12-24): the defaults against the floor tracer and the uniform
# walk at each density, with the warm-up counted in time (0.3 s a variant, 2 s on the first); two
# rounds of the GPU suite at 20 frames a variant, primary and with shadows. Results in $OUT/r,
# packed by the caller. ROUNDS=N sets the rounds, RES=WxH keeps the cases of one image size.
B=.bundle/gt; A=$B/assets; R=$OUT/r; mkdir -p $R; date | tee -a $R/times.log
V=default,primary-default
V=$V,uniform-lambda4,uniform-lambda8,uniform-lambda16,primary-uniform-lambda4,primary-uniform-lambda8,primary-uniform-lambda16
V=$V,uniform-radii-flip,primary-uniform-radii-flip
V=$V,baseline-lambda4,baseline-lambda8,baseline-lambda16,primary-baseline-lambda4,primary-baseline-lambda8,primary-baseline-lambda16
bash $B/run.sh devices > $R/devices.log 2>&1
for r in $(seq 1 ${ROUNDS:-2}); do
  timeout 200 bash $B/run.sh bench --suite gpu --assets $A --frames 20 --variants $V ${RES:+--res $RES} --json $R/suite-$r.json > $R/suite-$r.log 2>&1
  echo "round $r rc=$? at ${SECONDS}s" | tee -a $R/times.log
done
date | tee -a $R/times.log
