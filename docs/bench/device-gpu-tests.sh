#!/usr/bin/env bash
# The GPU correctness tests on the device machine, with validation layers on: the GPU-vs-reference
# suite (real kernel, lean loop, baseline kernel with and without its shadow ray), every GPU variant bit-identical, and the
# stability GPU tests. Called by the device-run scripts after their benchmarks:
#   bash docs/bench/device-gpu-tests.sh LOG
# Needs the test bundle .bundle/gtt (see device-run-3.sh). NVIDIA's Vulkan driver is reached
# headless through its EGL library, named in a private ICD file.
log=${1:?usage: device-gpu-tests.sh LOG}
T=$(cd .bundle/gtt && pwd)
icd=$(mktemp /tmp/icd.XXXX.json)
api=$(sed -n 's/.*"api_version" *: *"\([^"]*\)".*/\1/p' /usr/share/vulkan/icd.d/nvidia_icd.json 2>/dev/null)
printf '{"file_format_version":"1.0.1","ICD":{"library_path":"libEGL_nvidia.so.0","api_version":"%s"}}\n' "${api:-1.3.0}" > $icd
export VK_DRIVER_FILES=$icd VK_ICD_FILENAMES=$icd LD_LIBRARY_PATH=$T/lib VK_LAYER_PATH=$T/layers GT_VALIDATION=1
timeout 150 $T/render_tests --gtest_filter='*GpuVsReference*:GpuVariants*:BaselineKernel*' > $log 2>&1; echo "render_tests rc=$?" | tee -a $log
timeout 150 $T/stability_tests --gtest_filter='*Gpu*' >> $log 2>&1; echo "stability_tests rc=$?" | tee -a $log
grep -E "PASSED|FAILED" $log | head -20
