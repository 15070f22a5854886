#!/usr/bin/env bash
# Device-machine run 8 (2026-12-16): three builds in alternation at hagrid's cameras (1920x1080,
# both grids, primary and primary + shadow): the second session's final shader (685222d,
# .bundle/prev), run 7's (the triangle test computing det and the t numerator before its inside
# test returns, .bundle/r7) and this build (the inside test first again, .bundle/gt); then this
# build over the GPU suite and the GPU tests with validation.
# Bundles: device-run-3.sh's, plus ../shared/tools/device-bundle .bundle/prev <685222d build>/gridtrace
# and .bundle/r7 <run-7 build>/gridtrace (same assets from .bundle/gt).
A=.bundle/gt/assets; date
for round in 1 2; do for b in prev r7 gt; do
  bash .bundle/$b/run.sh bench --suite gpu --assets $A --view hagrid --res 1920x1080 --frames 15 \
    --variants default,primary-default,adaptive,primary-adaptive --json $OUT/ab-$b-$round.json > /dev/null 2>&1
done; done
for f in $OUT/ab-*.json; do
  awk -v f=$(basename $f .json) '/"mrays_pixels":/{m=$2} /"scene":/{sc=$2} /"variant":/{v=$2} /^ *}/{if (m!="") print f, sc, v, m; m=""}' $f
done | tr -d '",' | sort -k2,3 -k1,1 > $OUT/ab.log; cat $OUT/ab.log
date
bash .bundle/gt/run.sh bench --suite gpu --assets $A --frames 10 --variants default,primary-default,adaptive,primary-adaptive,primary-baseline,primary-baseline-woop --json $OUT/final.json > $OUT/final.log 2>&1; echo "final rc=$?"; date
T=$(cd .bundle/gtt && pwd)
icd=$(mktemp /tmp/icd.XXXX.json)
api=$(sed -n 's/.*"api_version" *: *"\([^"]*\)".*/\1/p' /usr/share/vulkan/icd.d/nvidia_icd.json 2>/dev/null)
printf '{"file_format_version":"1.0.1","ICD":{"library_path":"libEGL_nvidia.so.0","api_version":"%s"}}\n' "${api:-1.3.0}" > $icd
( export VK_DRIVER_FILES=$icd VK_ICD_FILENAMES=$icd LD_LIBRARY_PATH=$T/lib VK_LAYER_PATH=$T/layers GT_VALIDATION=1
  timeout 150 $T/render_tests --gtest_filter='*GpuVsReference*:GpuVariants*' > $OUT/tests.log 2>&1; echo "render_tests rc=$?" | tee -a $OUT/tests.log
  timeout 150 $T/stability_tests --gtest_filter='*Gpu*' >> $OUT/tests.log 2>&1; echo "stability_tests rc=$?" | tee -a $OUT/tests.log )
grep -E "PASSED|FAILED" $OUT/tests.log | head -20; tar czf $OUT/ab-json.tar.gz -C $OUT $(cd $OUT && ls ab-*.json) && rm $OUT/ab-*.json; date
