#!/usr/bin/env bash
# Lavapipe A/B: bookworm's Mesa 22.3 (installed) against bookworm-backports' Mesa 25.0, without
# replacing the installed driver: the backports packages are downloaded and unpacked into a
# private folder and selected per run with VK_DRIVER_FILES. Runs alternate (22.3, 25.0, 22.3,
# 25.0) so that load from neighbours on a shared machine hits both alike.
#   bash docs/bench/mesa-ab.sh [OUT_PREFIX]     (from the repository root, after make build)
set -euo pipefail
out=${1:-docs/bench/$(date +%F)-lavapipe-ab}
priv=${TMPDIR:-/tmp}/gridtrace-mesa25
if [[ ! -e $priv/lvp25.json ]]; then
  ./setup.sh --backports-source  # bookworm-backports from this machine's mirror, nothing installed from it
  mkdir -p "$priv/deb" && (cd "$priv/deb" && apt-get download -t bookworm-backports mesa-vulkan-drivers mesa-libgallium libdrm2)
  for d in "$priv"/deb/*.deb; do dpkg -x "$d" "$priv/root"; done
  lib=$priv/root/usr/lib/x86_64-linux-gnu
  sed "s#\"library_path\": *\"[^\"]*\"#\"library_path\": \"$lib/libvulkan_lvp.so\"#" \
    "$priv/root/usr/share/vulkan/icd.d/lvp_icd.json" > "$priv/lvp25.json"
fi
lib=$priv/root/usr/lib/x86_64-linux-gnu
args=(bench --suite lavapipe --assets ../shared/assets --variants default,primary-default,adaptive,primary-adaptive --frames 9)
for round in 1 2; do
  ./build/gridtrace "${args[@]}" --json "$out-mesa22.3-r$round.json" > "$out-mesa22.3-r$round.log" 2>&1
  VK_DRIVER_FILES=$priv/lvp25.json VK_ICD_FILENAMES=$priv/lvp25.json LD_LIBRARY_PATH=$lib \
    ./build/gridtrace "${args[@]}" --json "$out-mesa25.0-r$round.json" > "$out-mesa25.0-r$round.log" 2>&1
done
grep -h "^device:" "$out"-mesa*-r1.log
