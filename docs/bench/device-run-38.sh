#!/usr/bin/env bash
# Device-machine run 38 (2026-12-24), run 37 cut to fit the device time left: one round of the GPU
# suite with the defaults, the floor tracer at lambda 4 and 8 and the uniform walk at lambda 4
# (primary and with shadows), the same suite's defaults at lattice fineness 0.33 and 0.3, voxel
# merging against none, then `render --stats` at hagrid's Sponza camera per fineness. Results in
# $OUT/r; no step starts after LIMIT seconds.
LIMIT=${LIMIT:-300}
B=.bundle/gt; A=$B/assets; R=$OUT/r; mkdir -p $R
go() { ((SECONDS < LIMIT)) && return 0; echo "skipped for time at ${SECONDS}s: $1" | tee -a $R/times.log; return 1; }
bash $B/run.sh devices > $R/devices.log 2>&1
V=default,primary-default,primary-trace-only,uniform-lambda4,primary-uniform-lambda4
V=$V,baseline-lambda4,baseline-lambda8,primary-baseline-lambda4,primary-baseline-lambda8
timeout 120 bash $B/run.sh bench --suite gpu --assets $A --frames 20 --variants $V --json $R/suite.json > $R/suite.log 2>&1
echo "suite rc=$? at ${SECONDS}s" | tee -a $R/times.log
for f in 0.33 0.3; do
  go fineness-$f || break
  timeout 60 bash $B/run.sh bench --suite gpu --assets $A --frames 20 --variants default,primary-default,primary-trace-only \
    --lattice-fineness $f --json $R/fineness-$f.json > $R/fineness-$f.log 2>&1
  echo "fineness $f rc=$? at ${SECONDS}s" | tee -a $R/times.log
done
if go merge; then
  timeout 60 bash $B/run.sh bench --suite gpu --assets $A --frames 20 \
    --variants adaptive,primary-adaptive,adaptive-merge-flip,primary-adaptive-merge-flip --json $R/merge.json > $R/merge.log 2>&1
  echo "merge rc=$? at ${SECONDS}s" | tee -a $R/times.log
fi
S="--scene $A/sponza_dabrovic.obj --eye -15,3,0 --target 10,5,0 --fov 60 --res 1920x1080 --no-shadows --frames 20 --stats --out ''"
for f in 0.5 0.33 0.3; do
  go render-$f || break
  eval bash $B/run.sh render $S --lattice-fineness $f > $R/render-sponza-$f.log 2>&1
  eval bash $B/run.sh render $S --lattice-fineness $f --trace-only > $R/render-sponza-trace-$f.log 2>&1
  tail -qn1 $R/render-sponza-$f.log $R/render-sponza-trace-$f.log | tee -a $R/render.log
done
date | tee -a $R/times.log
