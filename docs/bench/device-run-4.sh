#!/usr/bin/env bash
# Device-machine experiment 4 (2026-12-16): where the textbook baseline kernel's lead comes
# from. The baseline (shaders/baseline.comp) moved toward the real kernel one piece at a time
# (exact insertion, the watertight test, inline triangles) beside the real kernel's primary
# variants, over the GPU suite; the adaptive grid at K = 3 and 4; the GPU tests with validation.
# Bundles as in device-run-3.sh; run with carry [".bundle"]. Results in $OUT.
B=.bundle/gt; R="bash $B/run.sh"; date
V=primary-default,primary-flat,primary-no-block-skip,primary-no-inline,primary-adaptive,primary-baseline,primary-baseline-exact,primary-baseline-woop,primary-baseline-inline,primary-baseline-exact-woop-inline
$R bench --suite gpu --assets $B/assets --frames 10 --variants $V --json $OUT/bisect.json > $OUT/bisect.log 2>&1; echo "bisect rc=$?"; date
grep -E "hagrid|inside" $OUT/bisect.log | grep -v "adaptive grid" | cut -d'|' -f2,3,4,6,8,9 | head -60
for k in 3 4; do $R bench --suite gpu --assets $B/assets --frames 10 --variants primary-adaptive,adaptive --max-per-voxel $k --json $OUT/adaptive-K$k.json > $OUT/adaptive-K$k.log 2>&1; done; echo "K done"; date
T=$(cd .bundle/gtt && pwd)
icd=$(mktemp /tmp/icd.XXXX.json)
api=$(sed -n 's/.*"api_version" *: *"\([^"]*\)".*/\1/p' /usr/share/vulkan/icd.d/nvidia_icd.json 2>/dev/null)
printf '{"file_format_version":"1.0.1","ICD":{"library_path":"libEGL_nvidia.so.0","api_version":"%s"}}\n' "${api:-1.3.0}" > $icd
( export VK_DRIVER_FILES=$icd VK_ICD_FILENAMES=$icd LD_LIBRARY_PATH=$T/lib VK_LAYER_PATH=$T/layers GT_VALIDATION=1
  timeout 150 $T/render_tests --gtest_filter='*GpuVsReference*:GpuVariants*' > $OUT/tests.log 2>&1; echo "render_tests rc=$?" | tee -a $OUT/tests.log
  timeout 100 $T/stability_tests --gtest_filter='*Gpu*' >> $OUT/tests.log 2>&1; echo "stability_tests rc=$?" | tee -a $OUT/tests.log )
grep -E "PASSED|FAILED" $OUT/tests.log | head -20; date
