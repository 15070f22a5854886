#!/usr/bin/env bash
# Device-machine run 35 (2026-12-23): texel views one group of arrays at a time on the GPU
# (bench variants texel-lookup: the voxel map, lookup words and split tree; texel-cells: the
# adaptive voxels and uniform cell starts; texel-refs: the references and inline copies;
# texel-tris: the triangles; texel-lookup-cells), against storage buffers (the GPU default);
# two rounds of the GPU suite at 30 frames a variant. Results in $OUT/r, packed by the caller.
B=.bundle/gt; A=$B/assets; R=$OUT/r; mkdir -p $R; date | tee -a $R/times.log
V=primary-trace-only,primary-trace-only-texel-lookup,primary-trace-only-texel-cells,primary-trace-only-texel-refs,primary-trace-only-texel-lookup-cells
V=$V,primary-default,primary-texel-lookup,primary-texel-cells,primary-texel-refs,primary-texel-tris,primary-texel-lookup-cells
V=$V,default,texel-lookup,texel-lookup-cells
for r in 1 2; do
  timeout 150 bash $B/run.sh bench --suite gpu --assets $A --frames 30 --variants $V --json $R/suite-$r.json > $R/suite-$r.log 2>&1
  echo "round $r rc=$? at ${SECONDS}s" | tee -a $R/times.log
done
date | tee -a $R/times.log
