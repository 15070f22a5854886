#!/usr/bin/env bash
# Device-machine run 34 (2026-12-23): the GPU test suites (render_tests, stability_tests) on the
# H100 with validation layers on, after the texel views were added (the variant tables render
# every texel row). Bundle: ../shared/tools/device-bundle .bundle/gtt build/tests/render_tests
# build/tests/stability_tests, plus the validation layer's library in .bundle/gtt/lib and its
# manifest in .bundle/gtt/layers. Results in $OUT/r, packed by the caller.
T=.bundle/gtt; R=$OUT/r; mkdir -p $R; date | tee -a $R/times.log
export VK_LAYER_PATH=$PWD/$T/layers GT_VALIDATION=1
timeout 280 bash $T/run.sh --gtest_brief=1 > $R/render_tests.log 2>&1; echo "render_tests rc=$? at ${SECONDS}s" | tee -a $R/times.log
sed -i "s|exec \"\$here/render_tests\"|exec \"\$here/stability_tests\"|" $T/run.sh
timeout 200 bash $T/run.sh --gtest_brief=1 > $R/stability_tests.log 2>&1; echo "stability_tests rc=$? at ${SECONDS}s" | tee -a $R/times.log
tail -5 $R/render_tests.log $R/stability_tests.log
date | tee -a $R/times.log
