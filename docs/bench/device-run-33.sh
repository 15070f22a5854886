#!/usr/bin/env bash
# Device-machine run 33 (2026-12-23): the walks' arrays and the triangles read through texel
# views (texelFetch of uniform texel buffers: the *-texel-flip variants, the GPU default being
# storage-buffer loads); four rounds of the GPU suite at 30 frames a variant, trace-only, primary
# and with shadows; hits compared at hagrid's Sponza camera; the large scenes both ways.
# Results in $OUT/r, packed by the caller.
B=.bundle/gt; A=$B/assets; R=$OUT/r; mkdir -p $R; date | tee -a $R/times.log
V=primary-trace-only,primary-trace-only-texel-flip,primary-default,primary-texel-flip,default,texel-flip
bash $B/run.sh devices > $R/devices.log 2>&1
for r in 1 2 3 4; do
  timeout 100 bash $B/run.sh bench --suite gpu --assets $A --frames 30 --variants $V --json $R/suite-$r.json > $R/suite-$r.log 2>&1
  echo "round $r rc=$? at ${SECONDS}s" | tee -a $R/times.log
done
for t in off on; do
  bash $B/run.sh render --scene $A/sponza_dabrovic.obj --eye -15,3,0 --target 10,5,0 --fov 60 --res 1920x1080 --trace-only --texel-loads $t --out '' --dump-hits $R/hits-$t > /dev/null 2>&1
  md5sum $R/hits-${t}_t.bin $R/hits-${t}_prim.bin 2>/dev/null | tee -a $R/times.log
  rm -f $R/hits-${t}_*.bin
done
for t in off on off on; do
  for s in random:1000000 $A/bunnies.json; do
    timeout 60 bash $B/run.sh render --scene $s --res 1920x1080 --frames 20 --texel-loads $t --out '' 2>&1 | grep -E "^device=|rror" >> $R/large.log
  done
done
date | tee -a $R/times.log
