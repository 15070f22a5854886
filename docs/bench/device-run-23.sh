#!/usr/bin/env bash
# Device-machine run 23 (2026-12-23): an A/B of the path loop's light visit moved to the end of
# each iteration, so that without shadow rays and bounces the loop ends after the camera ray
# statically (shaders/shading.glsl; the same images), against the build before it (bundled as
# .bundle/gt/gridtrace-old with run-old.sh, a copy of run.sh that runs it). The defaults on every
# GPU-suite case, primary and with shadows, alternating, two rounds; registers and local memory
# in pipeline_stats. Results in $OUT/r, packed into $OUT/run23.tar.gz by the caller.
B=.bundle/gt; A=$B/assets; R=$OUT/r; mkdir -p $R; date | tee -a $R/times.log
for i in 1 2; do
  for b in run-old run; do
    timeout 100 bash $B/$b.sh bench --suite gpu --assets $A --frames 10 --no-variants --json $R/ab-$b-$i.json > $R/ab-$b-$i.log 2>&1
    echo "ab $b $i rc=$? at ${SECONDS}s" | tee -a $R/times.log
  done
done
date | tee -a $R/times.log
