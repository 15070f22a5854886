#!/usr/bin/env bash
# Device-machine experiment 4 (2026-12-16): where the textbook baseline kernel's lead comes
# from. The baseline (shaders/baseline.comp) moved toward the real kernel one piece at a time
# (exact insertion, the watertight test, inline triangles) beside the real kernel's primary
# variants, over the GPU suite; the adaptive grid at K = 3 and 4; the GPU tests with validation.
# Bundles as in device-run-3.sh; run with carry [".bundle"]. Results in $OUT.
B=.bundle/gt; R="bash $B/run.sh"; date
V=primary-default,primary-flat,primary-no-block-skip,primary-no-inline,primary-adaptive,primary-baseline,primary-baseline-exact,primary-baseline-woop,primary-baseline-inline,primary-baseline-exact-woop-inline
$R bench --suite gpu --assets $B/assets --frames 10 --variants $V --json $OUT/bisect.json > $OUT/bisect.log 2>&1; echo "bisect rc=$?"; date
grep -E "hagrid|inside" $OUT/bisect.log | grep -v "adaptive grid" | cut -d'|' -f2,3,4,6,8,9 | head -60
for k in 3 4; do $R bench --suite gpu --assets $B/assets --frames 10 --variants primary-adaptive,adaptive --max-per-voxel $k --json $OUT/adaptive-K$k.json > $OUT/adaptive-K$k.log 2>&1; done; echo "K done"; date
bash docs/bench/device-gpu-tests.sh $OUT/tests.log
date
