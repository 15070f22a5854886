#!/usr/bin/env bash
# Device-machine run 39 (2026-12-24): the H100 at hagrid's Sponza and bunny cameras (1920x1080,
# primary, shaded and trace-only, two runs each), then the GPU suite's Cornell cases with the
# defaults and the floor tracer (20 frames). Results in $OUT/r.
B=.bundle/gt; A=$B/assets; R=$OUT/r; mkdir -p $R
bash $B/run.sh devices > $R/devices.log 2>&1
S="--scene $A/sponza_dabrovic.obj --eye -15,3,0 --target 10,5,0 --fov 60 --res 1920x1080 --no-shadows --frames 20 --stats --out ''"
Y="--scene $A/bunny.obj --eye 0.10285,0.19993,0.19795 --target -0.01684,0.11015,-0.00154 --fov 60 --res 1920x1080 --no-shadows --frames 20 --stats --out ''"
for i in 1 2; do
  for c in S Y; do
    eval bash $B/run.sh render \$$c > $R/render-$c-$i.log 2>&1
    eval bash $B/run.sh render \$$c --trace-only > $R/render-$c-trace-$i.log 2>&1
  done
done
tail -qn1 $R/render-*.log | tee $R/render.log
timeout 60 bash $B/run.sh bench --suite gpu --assets $A --frames 20 --only cornell \
  --variants default,primary-default,primary-trace-only,baseline-lambda4,baseline-lambda8,primary-baseline-lambda4,primary-baseline-lambda8 \
  --json $R/cornell.json > $R/cornell.log 2>&1
echo "cornell rc=$? at ${SECONDS}s" | tee -a $R/times.log
