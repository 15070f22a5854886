#!/usr/bin/env bash
# Device-machine run 32 (2026-12-23): large scenes with the direct path and the flattening that
# frees the leaves' lists with the tree (build 4c633e1): the 145 bunnies (10.07 M triangles, a
# scene file) and random:1000000 at 1920x1080, with shadows, primary and trace-only, each with
# `render --stats`. Results in $OUT/r.
B=.bundle/gt; A=$B/assets; R=$OUT/r; mkdir -p $R; date | tee -a $R/times.log
for s in "$A/bunnies.json" "random:1000000"; do
  for f in "" "--no-shadows" "--trace-only"; do
    timeout 120 bash $B/run.sh render --scene "$s" --res 1920x1080 --frames 10 --stats $f --out '' > $R/log.txt 2>&1
    echo "rc=$? $s $f" | tee -a $R/render.log
    grep -E "^grid:|build time|^rays:|bytes bound" $R/log.txt | tee -a $R/render.log
    tail -1 $R/log.txt | tee -a $R/render.log
  done
done
rm -f $R/log.txt
date | tee -a $R/times.log
