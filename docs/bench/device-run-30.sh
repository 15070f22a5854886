#!/usr/bin/env bash
# Device-machine run 30 (2026-12-23): the adaptive walk's voxel box and exit distances computed
# after the voxel's triangle tests instead of before them, so they are not live across the tests
# (B: the voxel's record held; C: only its index held and the record loaded again) against the
# build before (A), three alternating rounds of the GPU suite at 30 frames a variant, trace-only,
# primary and with shadows. Results in $OUT/r, packed by the caller.
B=.bundle/gt; A=$B/assets; R=$OUT/r; mkdir -p $R; date | tee -a $R/times.log
V=primary-trace-only,primary-default,default
for r in 1 2 3; do
  for b in A B C; do
    timeout 60 bash $B/run-$b.sh bench --suite gpu --assets $A --frames 30 --variants $V --json $R/suite-$b$r.json > $R/suite-$b$r.log 2>&1
    echo "$b$r rc=$? at ${SECONDS}s" | tee -a $R/times.log
  done
done
date | tee -a $R/times.log
