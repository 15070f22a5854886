#!/usr/bin/env bash
# Device-machine experiment 6 (2026-12-16): the lean uniform loop with block skipping only from
# empty cells (--loop lean) and without (lean-no-block-skip) against the masked walk and the
# adaptive grid over the GPU suite, primary and primary + shadow; lean with late barycentrics;
# the GPU tests with validation. Bundles as in device-run-3.sh.
B=.bundle/gt; R="bash $B/run.sh"; date
V=primary-default,primary-lean,primary-lean-no-block-skip,primary-adaptive,default,lean,lean-no-block-skip,adaptive
$R bench --suite gpu --assets $B/assets --frames 10 --variants $V --json $OUT/lean2.json > $OUT/lean2.log 2>&1; echo "lean2 rc=$?"; date
grep -v "adaptive grid" $OUT/lean2.log | grep "|" | cut -d'|' -f2,3,4,6,8,9,10 | tail -n +3
$R bench --suite gpu --assets $B/assets --frames 10 --variants primary-lean,lean,primary-adaptive,adaptive --late-bary on --json $OUT/lean2-latebary.json > $OUT/lean2-latebary.log 2>&1; echo "late rc=$?"; date
grep -h "hagrid" $OUT/lean2-latebary.log | grep -v "adaptive grid" | cut -d'|' -f2,3,4,6,8,9,10
bash docs/bench/device-gpu-tests.sh $OUT/tests.log
date
