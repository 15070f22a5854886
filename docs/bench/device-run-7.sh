#!/usr/bin/env bash
# Device-machine run 7 (2026-12-16): this build's defaults (GPU: lean uniform loop) over the GPU
# suite, primary and primary + shadow, both grids, beside the baseline kernel (the issue's
# floor) with bounding-box and exact insertion; the GPU tests with validation.
# Bundles as in device-run-3.sh; run with carry [".bundle"].
B=.bundle/gt; R="bash $B/run.sh"; date
V=default,primary-default,adaptive,primary-adaptive,primary-nested,primary-baseline,primary-baseline-exact,primary-baseline-woop
$R bench --suite gpu --assets $B/assets --frames 10 --variants $V --json $OUT/final.json > $OUT/final.log 2>&1; echo "final rc=$?"; date
grep -E "hagrid" $OUT/final.log | grep -v "adaptive grid" | cut -d'|' -f2,3,4,6,8,9,10
T=$(cd .bundle/gtt && pwd)
icd=$(mktemp /tmp/icd.XXXX.json)
api=$(sed -n 's/.*"api_version" *: *"\([^"]*\)".*/\1/p' /usr/share/vulkan/icd.d/nvidia_icd.json 2>/dev/null)
printf '{"file_format_version":"1.0.1","ICD":{"library_path":"libEGL_nvidia.so.0","api_version":"%s"}}\n' "${api:-1.3.0}" > $icd
( export VK_DRIVER_FILES=$icd VK_ICD_FILENAMES=$icd LD_LIBRARY_PATH=$T/lib VK_LAYER_PATH=$T/layers GT_VALIDATION=1
  timeout 150 $T/render_tests --gtest_filter='*GpuVsReference*:GpuVariants*' > $OUT/tests.log 2>&1; echo "render_tests rc=$?" | tee -a $OUT/tests.log
  timeout 100 $T/stability_tests --gtest_filter='*Gpu*' >> $OUT/tests.log 2>&1; echo "stability_tests rc=$?" | tee -a $OUT/tests.log )
grep -E "PASSED|FAILED" $OUT/tests.log | head -20; date
