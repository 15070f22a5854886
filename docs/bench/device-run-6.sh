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
T=$(cd .bundle/gtt && pwd)
icd=$(mktemp /tmp/icd.XXXX.json)
api=$(sed -n 's/.*"api_version" *: *"\([^"]*\)".*/\1/p' /usr/share/vulkan/icd.d/nvidia_icd.json 2>/dev/null)
printf '{"file_format_version":"1.0.1","ICD":{"library_path":"libEGL_nvidia.so.0","api_version":"%s"}}\n' "${api:-1.3.0}" > $icd
( export VK_DRIVER_FILES=$icd VK_ICD_FILENAMES=$icd LD_LIBRARY_PATH=$T/lib VK_LAYER_PATH=$T/layers GT_VALIDATION=1
  timeout 150 $T/render_tests --gtest_filter='*GpuVsReference*:GpuVariants*' > $OUT/tests.log 2>&1; echo "render_tests rc=$?" | tee -a $OUT/tests.log
  timeout 100 $T/stability_tests --gtest_filter='*Gpu*' >> $OUT/tests.log 2>&1; echo "stability_tests rc=$?" | tee -a $OUT/tests.log )
grep -E "PASSED|FAILED" $OUT/tests.log | head -20; date
