#!/usr/bin/env bash
# Device-machine run 21 (2026-12-17), the first on an H100 since the packed shading normals, the
# front-only lamp and the grid-lookup cache fix. Each result is written to $OUT as soon as it
# exists so that a run cut short still returns what it measured:
# (1) `render` with no tuning flags at hagrid's Sponza camera (1920x1080, primary), shaded twice
#     and trace-only once;
# (2) the effects added one at a time (bench --suite effects), and the accuracy sweep, quick suite;
# (3) an A/B of the ray stack kept out of memory where nothing bounces (below);
# (4) the GPU correctness tests with validation (docs/bench/device-gpu-tests.sh);
# (5) the accuracy sweep, full suite, a knob at a time;
# (6) the GPU suite's core variants (device defaults, both grids, the paper's configuration, the
#     floor tracer at lambda 4/8/16 and watertight, flat and bricked maps, trace-only), then the
#     remaining tuning variants (schedule, shared cache, inline triangles, empty radii, tree
#     lookup, refinement, uniform lambda 4/8/16), for the device defaults;
# Bundles as in device-run-3.sh (.bundle/gt, .bundle/gtt).
# One call of the device tool runs at most 10 minutes, so the run is cut in three parts, each its
# own call: `bash device-run-21.sh a` runs (1)-(3), `c` runs (5), `b` runs (4), (6) and (7). A part
# starts no new step after LIMIT seconds (default 500) and says which it skipped.
PART=${1:-a}; LIMIT=${LIMIT:-500}
B=.bundle/gt; A=$B/assets; R=$OUT; date | tee -a $R/times.log
go() { # go PART: whether this call runs the part and has time left for another step
  [[ $PART == "$1" ]] || return 1
  ((SECONDS < LIMIT)) && return 0
  echo "skipped for time at ${SECONDS}s: part $1, step after line ${BASH_LINENO[0]}" | tee -a $R/times.log; return 1
}
summary() {
  awk '/"mrays_pixels":/{m=$2} /"mrays_total":/{t=$2} /"scene":/{sc=$2} /"view":/{vw=$2} /"width":/{w=$2} /"variant":/{v=$2} /"grid":/{g=$2} /"build_ms":/{b=$2} /"frame_ms_median":/{f=$2} /"bound_bytes":/{bb=$2} /^ *}/{if (m!="") print sc, vw, w, v, g, m, t, f, b, bb; m=""}' $1 | tr -d '",'
}
# (1) hagrid's Sponza camera, the defaults.
H="--scene $A/sponza_dabrovic.obj --eye -15,3,0 --target 10,5,0 --fov 60 --res 1920x1080 --no-shadows --frames 20 --out ''"
if go a; then
  for i in 1 2; do eval bash $B/run.sh render $H 2>&1 | tail -1 | tee -a $R/render.log; done
  eval bash $B/run.sh render $H --trace-only 2>&1 | tail -1 | tee -a $R/render.log
fi
# (2) effects, accuracy quick suite.
if go a; then
  timeout 60 bash $B/run.sh bench --suite effects --frames 10 > $R/effects.log 2>&1
  echo "effects rc=$?" | tee -a $R/times.log; date | tee -a $R/times.log; tail -3 $R/effects.log
fi
if go a; then
  timeout 150 bash $B/run.sh accuracy --suite quick --out $R/accuracy-quick --no-plots > $R/accuracy-quick.log 2>&1
  echo "accuracy quick rc=$?" | tee -a $R/times.log; date | tee -a $R/times.log
fi
# (3) A/B: the build above against the same code with the camera ray kept out of the ray-stack
#      arrays where no bounce is compiled in, the defaults on every GPU-suite case, alternating,
#      two rounds; registers and local memory in pipeline_stats. The second binary is built with
#      docs/bench/device-run-21-stackless.patch applied (git apply; on lavapipe it measured no
#      difference) and bundled as .bundle/gt/gridtrace-stackless with run-stackless.sh, a copy of
#      run.sh that runs it.
for i in 1 2; do
  for b in run run-stackless; do
    go a || continue
    timeout 60 bash $B/$b.sh bench --suite gpu --assets $A --frames 10 --no-variants --json $R/ab-$b-$i.json > $R/ab-$b-$i.log 2>&1
    echo "ab $b $i rc=$?" | tee -a $R/times.log
  done
done
# (5) The full accuracy suite one knob at a time, each into its own folder, so that a run cut
#     short keeps the knobs it finished (docs/bench/merge-accuracy.py joins them into one
#     accuracy.json).
for k in triangle-test enlargement-uniform enlargement-adaptive shadow-offset lambda max-per-voxel expand \
         lattice-lambda schedule shared-cache sphereflake-detail spp light-samples max-depth; do
  go c || continue
  timeout 90 bash $B/run.sh accuracy --suite full --knobs $k --out $R/accuracy-full/$k --no-plots > $R/accuracy-full-$k.log 2>&1
  echo "accuracy full $k rc=$? at ${SECONDS}s" | tee -a $R/times.log
done
# (4) the GPU correctness tests with validation.
if go b; then bash docs/bench/device-gpu-tests.sh $R/tests.log; date | tee -a $R/times.log; fi
# (6) the GPU suite's core variants, then the tuning variants.
V=default,primary-default,uniform,primary-uniform,adaptive,primary-adaptive,method-uniform,primary-method-uniform
V=$V,method-adaptive,primary-method-adaptive,primary-baseline,primary-baseline-woop
V=$V,primary-baseline-lambda4,primary-baseline-lambda8,primary-baseline-lambda16
V=$V,adaptive-flat-map,adaptive-bricked-map,primary-trace-only,primary-adaptive-trace-only
if go b; then
  timeout 200 bash $B/run.sh bench --suite gpu --assets $A --frames 10 --variants $V --json $R/suite.json > $R/suite.log 2>&1
  echo "suite rc=$?" | tee -a $R/times.log; date | tee -a $R/times.log
  summary $R/suite.json > $R/summary.log; grep -E "hagrid 1920" $R/summary.log
fi
W=schedule-flip,primary-schedule-flip,shared-flip,primary-shared-flip,no-inline,primary-no-inline
W=$W,uniform-radii-flip,primary-uniform-radii-flip,adaptive-tree,primary-adaptive-tree
W=$W,adaptive-refine-flip,primary-adaptive-refine-flip,primary-uniform-lambda4,primary-uniform-lambda8,primary-uniform-lambda16
if go b; then
  timeout 150 bash $B/run.sh bench --suite gpu --assets $A --frames 10 --variants $W --json $R/tuning.json > $R/tuning.log 2>&1
  echo "tuning rc=$?" | tee -a $R/times.log; date | tee -a $R/times.log
  summary $R/tuning.json > $R/tuning-summary.log
fi
# (7) large scenes on the GPU: a million random triangles on both grids, and 145 instances of
#     the bunny (10.07 M triangles) on a 12 x 12 x 2 lattice 0.25 apart, as docs/large-scenes.md
#     renders them on llvmpipe (the scene file, .bundle/gt/assets/bunnies.json, is written beside
#     bunny.obj by the bundling step: python3 docs/bench/bunnies.py > .bundle/gt/assets/bunnies.json).
for g in uniform adaptive; do
  go b || continue
  timeout 100 bash $B/run.sh render --scene random:1000000 --grid $g --res 1920x1080 --frames 5 --out '' --stats > $R/large-random-$g.log 2>&1
  echo "random:1000000 $g rc=$?" | tee -a $R/times.log; tail -1 $R/large-random-$g.log
done
if go b; then
  timeout 100 bash $B/run.sh render --scene $A/bunnies.json --res 1920x1080 --frames 5 --out '' --stats > $R/large-bunnies.log 2>&1
  echo "bunnies rc=$?" | tee -a $R/times.log; tail -1 $R/large-bunnies.log; date | tee -a $R/times.log
fi
