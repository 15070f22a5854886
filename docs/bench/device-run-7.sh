#!/usr/bin/env bash
# Device-machine run 7 (2026-12-16): this build's defaults (GPU: lean uniform loop) over the GPU
# suite, primary and primary + shadow, both grids, beside the baseline kernel (the
# floor) with bounding-box and exact insertion; the GPU tests with validation.
# Bundles as in device-run-3.sh; run with carry [".bundle"].
B=.bundle/gt; R="bash $B/run.sh"; date
V=default,primary-default,adaptive,primary-adaptive,primary-nested,primary-baseline,primary-baseline-exact,primary-baseline-woop
$R bench --suite gpu --assets $B/assets --frames 10 --variants $V --json $OUT/final.json > $OUT/final.log 2>&1; echo "final rc=$?"; date
grep -E "hagrid" $OUT/final.log | grep -v "adaptive grid" | cut -d'|' -f2,3,4,6,8,9,10
bash docs/bench/device-gpu-tests.sh $OUT/tests.log
date
