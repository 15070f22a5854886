#!/usr/bin/env bash
# The device-machine experiment prepared on 2026-12-16 (its compact form ran at 05:15 UTC:
# docs/bench/2026-12-16-h100-*).
# Bundle first, from the repository root (.bundle/ is listed in .git/info/exclude):
#   ../shared/tools/device-bundle .bundle/gt build/gridtrace ../shared/assets
#   ../shared/tools/device-bundle .bundle/gtt build/tests/render_tests build/tests/stability_tests
#   cp /usr/lib/x86_64-linux-gnu/libVkLayer_khronos_validation.so .bundle/gtt/lib/
#   mkdir -p .bundle/gtt/layers && cp /usr/share/vulkan/explicit_layer.d/VkLayer_khronos_validation.json .bundle/gtt/layers/
# then run `bash docs/bench/device-sweep.sh` through the device tool with carry [".bundle"];
# results land in $OUT (sweep-*.json/log, tests.log, matrix-*.json/log).
B=.bundle/gt; R="bash $B/run.sh"; date
P=default,flat,mailbox4,mailbox8,mailbox8-flat,eager-flip,radii-flip,radii-flip-mailbox8,fused-shear,fused-shear-mailbox8,adaptive,adaptive-flat,adaptive-mailbox8,adaptive-refine-flip,adaptive-refine-flip-mailbox8,adaptive-refine-flip-mailbox8-flat,adaptive-fused-shear-refine-flip-mailbox8
PV=$(echo $P | sed 's/\([^,]*\)/primary-\1/g'),primary-flat-refs2,primary-lambda12-mailbox8,primary-lambda16-mailbox8,primary-lambda16-mailbox8-radii-flip
sc=sponza; $R bench --suite gpu --assets $B/assets --only $sc --view hagrid --res 1920x1080 --frames 10 --variants $PV,default,mailbox8,fused-shear-mailbox8,adaptive,adaptive-refine-flip-mailbox8,adaptive-fused-shear-refine-flip-mailbox8 --json $OUT/sweep-$sc.json > $OUT/sweep-$sc.log 2>&1; grep -v "adaptive grid" $OUT/sweep-$sc.log | grep "|" | cut -d'|' -f6,8-10; date
bash docs/bench/device-gpu-tests.sh $OUT/tests.log; date
sc=bunny.obj; $R bench --suite gpu --assets $B/assets --only $sc --view hagrid --res 1920x1080 --frames 10 --variants $PV,default,mailbox8,fused-shear-mailbox8,adaptive,adaptive-refine-flip-mailbox8,adaptive-fused-shear-refine-flip-mailbox8 --json $OUT/sweep-$sc.json > $OUT/sweep-$sc.log 2>&1; grep -v "adaptive grid" $OUT/sweep-$sc.log | grep "|" | cut -d'|' -f6,8-10; date
M=default,primary-default,adaptive,primary-adaptive
$R bench --suite gpu --assets $B/assets --frames 10 --variants $M --mailbox 8 --fused-shear --refine-cost 0.5 --json $OUT/matrix-B.json > $OUT/matrix-B.log 2>&1; echo "B done"; date
$R bench --suite gpu --assets $B/assets --frames 10 --variants $M --json $OUT/matrix-A.json > $OUT/matrix-A.log 2>&1; echo "A done"; date
$R bench --suite gpu --assets $B/assets --frames 10 --variants $M --mailbox 8 --fused-shear --refine-cost 0.5 --loop flat --json $OUT/matrix-C.json > $OUT/matrix-C.log 2>&1; echo "C done"; date
