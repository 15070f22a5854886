#!/usr/bin/env bash
# Device-machine run 9 (2026-12-16): adaptive-grid build parameters at hagrid's Sponza camera
# (1920x1080, primary rays), this build: K x lattice lambda x refinement cost, single renders.
# Bundle as in device-run-3.sh (.bundle/gt); results in $OUT/sweep.log.
B=.bundle/gt; date
for k in 3 4 5 6; do for ll in 4 8 16; do for rc in 0.5 0.25; do
  line=$(bash $B/run.sh render --scene $B/assets/sponza_dabrovic.obj --grid adaptive --eye -15,3,0 --target 10,5,0 \
    --fov 60 --res 1920x1080 --no-shadows --frames 15 --out '' --max-per-voxel $k --lattice-lambda $ll --refine-cost $rc 2>&1 | tail -1)
  echo "K=$k lattice_lambda=$ll refine=$rc $(echo "$line" | grep -o 'frame_ms=[^ ]*\|mrays=[^ ]*' | tr '\n' ' ')" | tee -a $OUT/sweep.log
done; done; done
for k in 3 6; do bash $B/run.sh render --scene teapot-stadium --grid adaptive --res 512x512 --no-shadows --frames 15 --out '' --max-per-voxel $k --lattice-lambda 16 2>&1 | tail -1 | sed "s/^/teapot-stadium K=$k lattice_lambda=16 /" >> $OUT/sweep.log; done
date
