#!/usr/bin/env bash
# Device-machine run 25 (2026-12-23): the GPU tests with validation and `render` at hagrid's
# Sponza camera on the build after the bricked map's removal (two bindings and a specialization
# constant fewer) and the nearly-flat normals rule. Results in $OUT/r, packed by the caller.
B=.bundle/gt; A=$B/assets; R=$OUT/r; mkdir -p $R; date | tee -a $R/times.log
H="--scene $A/sponza_dabrovic.obj --eye -15,3,0 --target 10,5,0 --fov 60 --res 1920x1080 --no-shadows --frames 20 --out ''"
eval bash $B/run.sh render $H 2>&1 | tail -1 | tee -a $R/render.log
eval bash $B/run.sh render $H --trace-only 2>&1 | tail -1 | tee -a $R/render.log
bash docs/bench/device-gpu-tests.sh $R/tests.log
timeout 60 bash $B/run.sh render --scene $A/cornell_box.obj --res 1920x1080 --frames 10 --out '' --stats > $R/cornell.log 2>&1; tail -1 $R/cornell.log
date | tee -a $R/times.log
