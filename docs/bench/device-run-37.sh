#!/usr/bin/env bash
# Device-machine run 37 (2026-12-24): run 36's matrix (the defaults against the floor tracer and
# the uniform walk at each density, primary and with shadows; one round), then the adaptive
# lattice's fineness (sub-voxels across a small triangle: 0.5, the default, against 0.33, 0.3 and
# 0.25; the GPU suite's defaults primary, trace-only and with shadows, twice alternating), then
# voxel merging against expansion alone (the adaptive grid with and without merging, twice
# alternating), then `render --stats` at hagrid's Sponza camera for each fineness (the bytes a
# frame binds).
# Results in $OUT/r, packed by the caller; no step starts after LIMIT seconds.
LIMIT=${LIMIT:-470}
B=.bundle/gt; A=$B/assets; R=$OUT/r; mkdir -p $R
go() { ((SECONDS < LIMIT)) && return 0; echo "skipped for time at ${SECONDS}s: $1" | tee -a $R/times.log; return 1; }
ROUNDS=1 timeout 230 bash docs/bench/device-run-36.sh
for r in 1 2; do
  for f in 0.5 0.33 0.3 0.25; do
    go fineness-$f-$r || break
    timeout 90 bash $B/run.sh bench --suite gpu --assets $A --frames 20 --variants default,primary-default,primary-trace-only \
      --lattice-fineness $f --json $R/fineness-$f-$r.json > $R/fineness-$f-$r.log 2>&1
    echo "fineness $f round $r rc=$? at ${SECONDS}s" | tee -a $R/times.log
  done
  go merge-$r || break
  timeout 90 bash $B/run.sh bench --suite gpu --assets $A --frames 20 \
    --variants adaptive,primary-adaptive,adaptive-merge-flip,primary-adaptive-merge-flip --json $R/merge-$r.json > $R/merge-$r.log 2>&1
  echo "merge round $r rc=$? at ${SECONDS}s" | tee -a $R/times.log
done
S="--scene $A/sponza_dabrovic.obj --eye -15,3,0 --target 10,5,0 --fov 60 --res 1920x1080 --no-shadows --frames 20 --stats --out ''"
for f in 0.5 0.33 0.3 0.25; do
  go render-$f || break
  eval bash $B/run.sh render $S --lattice-fineness $f > $R/render-sponza-$f.log 2>&1
  eval bash $B/run.sh render $S --lattice-fineness $f --trace-only > $R/render-sponza-trace-$f.log 2>&1
  tail -n1 $R/render-sponza-$f.log $R/render-sponza-trace-$f.log | tee -a $R/render.log
done
date | tee -a $R/times.log
