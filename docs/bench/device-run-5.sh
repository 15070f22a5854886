#!/usr/bin/env bash
# Device-machine experiment 5 (2026-12-16): the lean uniform loop (--loop lean: the baseline
# kernel's control flow inside the real kernel, same cells and hits) against the masked walk,
# the adaptive grid and the baseline with exact insertion, primary and primary + shadow; the
# lean loop at lambda 4 and 16; the GPU tests with validation. Bundles as in device-run-3.sh.
B=.bundle/gt; R="bash $B/run.sh"; date
V=primary-default,primary-lean,primary-adaptive,primary-baseline-exact,default,lean,adaptive
$R bench --suite gpu --assets $B/assets --frames 10 --variants $V --json $OUT/lean.json > $OUT/lean.log 2>&1; echo "lean rc=$?"; date
grep -v "adaptive grid" $OUT/lean.log | grep "|" | cut -d'|' -f2,3,4,6,8,9,10 | tail -n +3
for l in 4 16; do $R bench --suite gpu --assets $B/assets --frames 10 --variants primary-default,default --loop lean --lambda $l --json $OUT/lean-lambda$l.json > $OUT/lean-lambda$l.log 2>&1; done; echo "lambda done"; date
grep -h "hagrid" $OUT/lean-lambda*.log | cut -d'|' -f2,3,4,6,8,9,10
T=$(cd .bundle/gtt && pwd)
icd=$(mktemp /tmp/icd.XXXX.json)
api=$(sed -n 's/.*"api_version" *: *"\([^"]*\)".*/\1/p' /usr/share/vulkan/icd.d/nvidia_icd.json 2>/dev/null)
printf '{"file_format_version":"1.0.1","ICD":{"library_path":"libEGL_nvidia.so.0","api_version":"%s"}}\n' "${api:-1.3.0}" > $icd
( export VK_DRIVER_FILES=$icd VK_ICD_FILENAMES=$icd LD_LIBRARY_PATH=$T/lib VK_LAYER_PATH=$T/layers GT_VALIDATION=1
  timeout 150 $T/render_tests --gtest_filter='*GpuVsReference*:GpuVariants*' > $OUT/tests.log 2>&1; echo "render_tests rc=$?" | tee -a $OUT/tests.log
  timeout 100 $T/stability_tests --gtest_filter='*Gpu*' >> $OUT/tests.log 2>&1; echo "stability_tests rc=$?" | tee -a $OUT/tests.log )
grep -E "PASSED|FAILED" $OUT/tests.log | head -20; date
