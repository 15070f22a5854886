#!/usr/bin/env bash
# Device-machine run 31 (2026-12-23): the next reference loaded one ahead in the walks' triangle
# loop where triangles are read through the references (GPUs): D1 the index only, D2 the index
# and the triangle's vertices, against the build before (A); three alternating rounds of the GPU
# suite at 30 frames a variant, trace-only, primary and with shadows; hits compared at hagrid's
# Sponza camera. Results in $OUT/r, packed by the caller.
B=.bundle/gt; A=$B/assets; R=$OUT/r; mkdir -p $R; date | tee -a $R/times.log
V=primary-trace-only,primary-default,default
for r in 1 2 3; do
  for b in A D1 D2; do
    timeout 60 bash $B/run-$b.sh bench --suite gpu --assets $A --frames 30 --variants $V --json $R/suite-$b$r.json > $R/suite-$b$r.log 2>&1
    echo "$b$r rc=$? at ${SECONDS}s" | tee -a $R/times.log
  done
done
for b in A D1 D2; do
  bash $B/run-$b.sh render --scene $A/sponza_dabrovic.obj --eye -15,3,0 --target 10,5,0 --fov 60 --res 1920x1080 --trace-only --out '' --dump-hits $R/hits-$b > /dev/null 2>&1
  md5sum $R/hits-${b}_t.bin $R/hits-${b}_prim.bin 2>/dev/null | tee -a $R/times.log
  rm -f $R/hits-${b}_*.bin
done
date | tee -a $R/times.log
