#!/usr/bin/env bash
# Device-machine run 27 (2026-12-23): the camera ray and its hard shadow rays traced without the
# path loop ("new", .bundle/gt/run.sh) against the build before it (182f033, "old",
# .bundle/gt/run-old.sh), two alternating rounds of the GPU suite at 30 frames a variant, with
# and without shadows; then the GPU tests with validation. Results in $OUT/r, packed by the
# caller; no step starts after LIMIT seconds.
LIMIT=${LIMIT:-300}
B=.bundle/gt; A=$B/assets; R=$OUT/r; mkdir -p $R; date | tee -a $R/times.log
go() { ((SECONDS < LIMIT)) && return 0; echo "skipped for time at ${SECONDS}s: $1" | tee -a $R/times.log; return 1; }
V=default,primary-default
for r in 1 2; do
  for b in new old; do
    s=run.sh; [ $b = old ] && s=run-old.sh
    if go $b$r; then
      timeout 90 bash $B/$s bench --suite gpu --assets $A --frames 30 --variants $V --json $R/suite-$b$r.json > $R/suite-$b$r.log 2>&1
      echo "$b$r rc=$? at ${SECONDS}s" | tee -a $R/times.log
    fi
  done
done
if go tests; then bash docs/bench/device-gpu-tests.sh $R/tests.log; echo "tests at ${SECONDS}s" | tee -a $R/times.log; fi
date | tee -a $R/times.log
