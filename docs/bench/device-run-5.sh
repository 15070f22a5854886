#!/usr/bin/env bash
# Device-machine experiment 5 (2026-12-16): the lean uniform loop (--loop lean: the baseline
# kernel's control flow inside the real kernel, same cells and hits) against the masked walk,
# the adaptive grid and the baseline with exact insertion, primary and primary + shadow; the
# lean loop at lambda 4 and 16; the GPU tests with validation. Bundles as in device-run-3.sh.
B=.bundle/gt; R="bash $B/run.sh"; date
V=primary-default,primary-lean,primary-adaptive,primary-baseline-exact,default,lean,adaptive
$R bench --suite gpu --assets $B/assets --frames 10 --variants $V --json $OUT/lean.json > $OUT/lean.log 2>&1; echo "lean rc=$?"; date
grep -v "adaptive grid" $OUT/lean.log | grep "|" | cut -d'|' -f2,3,4,6,8,9,10 | tail -n +3
for l in 4 16; do $R bench --suite gpu --assets $B/assets --frames 10 --variants primary-default,default --loop lean --lambda $l --json $OUT/lean-lambda$l.json > $OUT/lean-lambda$l.log 2>&1; done; echo "lambda done"; date
grep -h "hagrid" $OUT/lean-lambda*.log | cut -d'|' -f2,3,4,6,8,9,10
bash docs/bench/device-gpu-tests.sh $OUT/tests.log
date
