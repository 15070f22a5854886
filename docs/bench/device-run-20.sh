#!/usr/bin/env bash
# Device-machine run 20 (2026-12-17): what run 19 could not measure on NVIDIA (the effects bench
# and the accuracy sweep stopped at VK_ERROR_OUT_OF_POOL_MEMORY: grid lookup variants were built
# anew on every frame), with that fixed: the effects added one at a time, the accuracy sweep
# (quick suite), the GPU tests of the lookup variants. Results written to $OUT as they come.
B=.bundle/gt; R=$OUT; date | tee $R/times.log
timeout 60 bash $B/run.sh bench --suite effects --frames 10 > $R/effects.log 2>&1
echo "effects rc=$?" | tee -a $R/times.log
timeout 240 bash $B/run.sh accuracy --suite quick --out $R/accuracy --no-plots > $R/accuracy.log 2>&1
echo "accuracy rc=$?" | tee -a $R/times.log; date | tee -a $R/times.log
tail -3 $R/effects.log; tail -3 $R/accuracy.log
