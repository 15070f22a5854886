#!/usr/bin/env bash
# Ran once, 2026-12-16 06:32 UTC, on an H200 with commit 235425c (its flags (--shear and
# --packed-box were removed afterwards); results docs/bench/2026-12-16-h200-run3-*).
# Device-machine experiment of 2026-12-16: the compact shear, late
# barycentrics, voxel face links and packed voxel box, each against the previous shader, at
# hagrid's Sponza camera (primary rays, 1920x1080); then the GPU suite with the new and with
# the previous walk shape (and the baseline kernel, the floor tracer); then the GPU tests with validation layers.
# Bundle first, from the repository root (.bundle/ is listed in .git/info/exclude):
#   ../shared/tools/device-bundle .bundle/gt build/gridtrace ../shared/assets
#   ../shared/tools/device-bundle .bundle/gtt build/tests/render_tests build/tests/stability_tests
#   cp /usr/lib/x86_64-linux-gnu/libVkLayer_khronos_validation.so .bundle/gtt/lib/
#   mkdir -p .bundle/gtt/layers && cp /usr/share/vulkan/explicit_layer.d/VkLayer_khronos_validation.json .bundle/gtt/layers/
# then run `bash docs/bench/device-run-3.sh` through the device tool with carry [".bundle"].
# Results in $OUT: sponza.log (+ sponza-json.tar.gz), suite-new.*, suite-old.*, tests.log.
B=.bundle/gt; R="bash $B/run.sh"; date
J=$(mktemp -d)
OLD="--shear rows --late-bary off --voxel-links off"
one() {  # name, flags...
  local n=$1; shift
  echo "## $n: $*" >> $OUT/sponza.log
  $R bench --suite gpu --assets $B/assets --only sponza --view hagrid --res 1920x1080 --frames 15 \
     --variants primary-default,primary-adaptive,primary-baseline "$@" --json $J/$n.json 2>&1 | grep -E "^base|primary-" | grep -v "adaptive grid" >> $OUT/sponza.log
  grep -o '"pipeline_stats": "[^"]*' $J/$n.json | grep -o 'Register_Count=[0-9]*' | head -3 | tr '\n' ' ' >> $OUT/sponza.log
  echo >> $OUT/sponza.log
}
one old $OLD
one compact --late-bary off --voxel-links off
one compact-late --voxel-links off
one new
one old-again $OLD
one new-again
one new-packed --packed-box on
one new-K3 --max-per-voxel 3
one new-K4 --max-per-voxel 4
one new-K5 --max-per-voxel 5
one new-refine025 --refine-cost 0.25
one new-flat --loop flat
one old-fused $OLD --fused-shear
one new-fused --fused-shear
cat $OUT/sponza.log | cut -c1-200; date
M=default,primary-default,adaptive,primary-adaptive
$R bench --suite gpu --assets $B/assets --frames 10 --variants $M,primary-baseline --json $OUT/suite-new.json > $OUT/suite-new.log 2>&1; echo "new done"; date
$R bench --suite gpu --assets $B/assets --frames 10 --variants $M $OLD --json $OUT/suite-old.json > $OUT/suite-old.log 2>&1; echo "old done"; date
tar czf $OUT/sponza-json.tar.gz -C $J .
bash docs/bench/device-gpu-tests.sh $OUT/tests.log
date
