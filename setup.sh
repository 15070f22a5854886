#!/usr/bin/env bash
# Installs what gridtrace needs on Debian 12 (bookworm), as root or through sudo.
#   ./setup.sh                   stock bookworm packages (Mesa 22.3 lavapipe)
#   ./setup.sh --mesa-backports  also Mesa 25 from bookworm-backports (the machine's own mirror)
#   ./setup.sh --backports-source  only add bookworm-backports as a source (installs nothing from
#                                it; docs/bench/mesa-ab.sh then unpacks Mesa 25 privately)
#   ./setup.sh --fuzz            also clang, libFuzzer and llvm-symbolizer (for .ci/fuzz)
# Does nothing but check when everything is already installed.
set -euo pipefail
cd "$(dirname "$0")"

packages=(
  build-essential cmake make pkg-config git ca-certificates
  libvulkan-dev mesa-vulkan-drivers vulkan-validationlayers vulkan-tools glslang-tools spirv-tools
  libglm-dev libstb-dev libtinyobjloader-dev libcli11-dev nlohmann-json3-dev libgtest-dev
  libglfw3-dev libimgui-dev xvfb xauth xdotool
  python3-matplotlib
  assimp-testmodels
)
# The sanitizer + fuzz job's compiler (clang 14, its libFuzzer/sanitizer runtimes, llvm-symbolizer).
fuzz_packages=(clang libclang-rt-14-dev llvm-14)
backports=0
for arg in "$@"; do
  case $arg in
    --mesa-backports) backports=2 ;;
    --backports-source) ((backports)) || backports=1 ;;
    --fuzz) packages+=("${fuzz_packages[@]}") ;;
    *) echo "setup.sh: unknown option $arg (known: --mesa-backports, --backports-source, --fuzz)" >&2; exit 2 ;;
  esac
done

SUDO=
if [[ $(id -u) -ne 0 ]]; then
  command -v sudo >/dev/null || { echo "setup.sh: run as root or install sudo" >&2; exit 1; }
  SUDO=sudo
fi
export DEBIAN_FRONTEND=noninteractive

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]})); then
  echo "setup.sh: installing ${missing[*]}"
  $SUDO apt-get update -q
  $SUDO apt-get install -y -q --no-install-recommends "${missing[@]}"
fi

if ((backports)); then
  # bookworm-backports from the mirror this machine already uses.
  mirror=$(sed -n 's/^URIs: *//p' /etc/apt/sources.list.d/*.sources 2>/dev/null | grep -v security | head -n 1)
  [[ -n $mirror ]] || mirror=$(awk '/^deb / && $2 !~ /security/ {print $2; exit}' /etc/apt/sources.list 2>/dev/null)
  [[ -n $mirror ]] || mirror=http://deb.debian.org/debian
  echo "deb $mirror bookworm-backports main" | $SUDO tee /etc/apt/sources.list.d/gridtrace-backports.list >/dev/null
  $SUDO apt-get update -q
  ((backports < 2)) || $SUDO apt-get install -y -q --no-install-recommends -t bookworm-backports mesa-vulkan-drivers
fi
echo "setup.sh: dependencies ready"
