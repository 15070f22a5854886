#!/usr/bin/env bash
# (Ran on the build of commit 3f1d42e; the walk ahead measured slower here and was removed after it.)
# Device-machine run 11 (2026-12-16): the walk ahead (--walk-ahead: the next
# voxel's map lookup / the next cell's range loaded before the current one's triangle tests) and
# the axis branch (now the uniform grid's GPU default) at hagrid's Sponza camera (1920x1080,
# primary), three rounds in alternation; K = 3 with and without the walk ahead; the GPU suite's
# default configurations as this build sets them, with --walk-ahead on, and with
# --axis-branch off; then the GPU tests with validation. Everything lands in one tarball
# ($OUT/run11.tar.gz; the device tool returns at most 8 files) plus a summary log.
# Bundles as in device-run-3.sh (.bundle/gt, .bundle/gtt).
B=.bundle/gt; A=$B/assets; R=/tmp/run11; mkdir -p $R; date | tee $R/times.log
V=primary-default,primary-walk-ahead-flip,primary-axis-branch-flip,primary-adaptive,primary-adaptive-walk-ahead-flip,primary-adaptive-axis-branch-flip,primary-baseline
for round in 1 2 3; do
  bash $B/run.sh bench --suite gpu --assets $A --only sponza --view hagrid --res 1920x1080 --frames 20 \
    --variants $V --json $R/sponza-$round.json > $R/sponza-$round.log 2>&1
done
bash $B/run.sh bench --suite gpu --assets $A --only sponza --view hagrid --res 1920x1080 --frames 20 --max-per-voxel 3 \
  --variants primary-adaptive,primary-adaptive-walk-ahead-flip --json $R/sponza-k3.json > $R/sponza-k3.log 2>&1
date | tee -a $R/times.log
for cfg in default ahead axisoff; do
  extra=""; [ $cfg = ahead ] && extra="--walk-ahead on"; [ $cfg = axisoff ] && extra="--axis-branch off"
  bash $B/run.sh bench --suite gpu --assets $A --frames 10 $extra \
    --variants default,primary-default,adaptive,primary-adaptive --json $R/suite-$cfg.json > $R/suite-$cfg.log 2>&1
  echo "suite $cfg rc=$?" | tee -a $R/times.log; date | tee -a $R/times.log
done
for f in $R/sponza-*.json $R/suite-*.json; do
  awk -v f=$(basename $f .json) '/"mrays_pixels":/{m=$2} /"scene":/{sc=$2} /"view":/{vw=$2} /"width":/{w=$2} /"variant":/{v=$2} /"pipeline_stats":/{r=$2} /^ *}/{if (m!="") print f, sc, vw, w, v, m, r; m=""}' $f
done | tr -d '",' > $R/summary.log
bash docs/bench/device-gpu-tests.sh $R/tests.log; date | tee -a $R/times.log
cp $R/summary.log $R/tests.log $R/times.log $OUT/; tar czf $OUT/run11.tar.gz -C $R .
sort -k5,5 -k1,1 $R/summary.log | grep sponza | grep 1920; tail -5 $R/times.log
