#!/usr/bin/env bash
# Device-machine run 10 (2026-12-16): the triangle test's axis branch (--axis-branch: one
# branch per triangle on the ray's dominant axis into the compact shear, against the shear map's
# three rows) at hagrid's Sponza camera (1920x1080, primary rays), three rounds in alternation,
# both grids and the Woop baseline; then with late barycentrics and K = 3; then the GPU suite's
# default configurations with the axis branch off and on; then the GPU tests with validation.
# Bundles as in device-run-3.sh (.bundle/gt, .bundle/gtt).
B=.bundle/gt; A=$B/assets; date
V=primary-default,primary-axis-branch-flip,primary-adaptive,primary-adaptive-axis-branch-flip,primary-baseline-woop,primary-baseline-woop-axis-branch-flip,primary-baseline
for round in 1 2 3; do
  bash $B/run.sh bench --suite gpu --assets $A --only sponza --view hagrid --res 1920x1080 --frames 20 \
    --variants $V --json $OUT/sponza-$round.json > $OUT/sponza-$round.log 2>&1
done
bash $B/run.sh bench --suite gpu --assets $A --only sponza --view hagrid --res 1920x1080 --frames 20 --axis-branch on \
  --late-bary on --variants primary-default,primary-adaptive --json $OUT/sponza-latebary.json > $OUT/sponza-latebary.log 2>&1
bash $B/run.sh bench --suite gpu --assets $A --only sponza --view hagrid --res 1920x1080 --frames 20 --axis-branch on \
  --max-per-voxel 3 --variants primary-adaptive,primary-adaptive-axis-branch-flip --json $OUT/sponza-k3.json > $OUT/sponza-k3.log 2>&1
for f in $OUT/sponza-*.json; do
  awk -v f=$(basename $f .json) '/"mrays_pixels":/{m=$2} /"variant":/{v=$2} /"pipeline_stats":/{r=$2} /^ *}/{if (m!="") print f, v, m, r; m=""}' $f
done | tr -d '",' | sort -k2,2 -k1,1 > $OUT/sponza.log; cat $OUT/sponza.log; date
for ab in off on; do
  bash $B/run.sh bench --suite gpu --assets $A --frames 10 --axis-branch $ab \
    --variants default,primary-default,adaptive,primary-adaptive --json $OUT/suite-$ab.json > $OUT/suite-$ab.log 2>&1
  echo "suite axis-branch $ab rc=$?"; date
done
bash docs/bench/device-gpu-tests.sh $OUT/tests.log; date
