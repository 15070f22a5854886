#!/usr/bin/env bash
# The adaptive grid's cold build against Embree's BVH build on the same two cores, alternating:
# each run is a fresh process (so each build pays its page faults, as a user's `render` does),
# build/build_time --reps 1 --threads 2 (the app's adaptive defaults) then build/embree_peer
# (rtcCommitScene, build quality high, two threads). MESH is a file under ../shared/assets or a
# procedural scene (random:100000). Prints one line per run and the medians:
#   bash docs/bench/build-vs-embree.sh [ROUNDS] [MESH...] > docs/bench/DATE-build-vs-embree.log
# GT_BUILD_TIME overrides the build_time binary (to compare two builds of it in one sitting).
S=${GT_ASSETS:-../shared/assets}; ROUNDS=${1:-5}; shift || true
meshes=("$@"); [ ${#meshes[@]} -eq 0 ] && meshes=(sponza_dabrovic.obj bunny.obj teapot.obj bunny_lowres.obj)
BT=${GT_BUILD_TIME:-./build/build_time}
echo "# $(git rev-parse --short HEAD 2>/dev/null), $(date -u '+%Y-%m-%d %H:%M UTC'), load $(cut -d' ' -f1-3 /proc/loadavg), $BT"
for m in "${meshes[@]}"; do
  g=(); e=()
  f="$S/$m"; [ -e "$f" ] || f="$m"  # a procedural scene (random:N) is named as it is
  for r in $(seq 1 "$ROUNDS"); do
    gm=$("$BT" --grid adaptive --reps 1 --threads 2 "$f" 2>&1 | grep -o 'median [0-9.]*' | cut -d' ' -f2)
    em=$(./build/embree_peer --frames 1 --res 8x8 "$f" 2>&1 | grep -o 'build_ms=[0-9.]*' | cut -d= -f2)
    g+=("$gm"); e+=("$em")
    echo "mesh=$m round=$r gridtrace_build_ms=$gm embree_build_ms=$em ratio=$(awk -v a="$gm" -v b="$em" 'BEGIN{printf "%.2f", a/b}')"
  done
  med() { printf '%s\n' "$@" | sort -g | awk '{a[NR]=$1} END{print (NR%2)?a[(NR+1)/2]:(a[NR/2]+a[NR/2+1])/2}'; }
  gmed=$(med "${g[@]}"); emed=$(med "${e[@]}")
  echo "mesh=$m median gridtrace_build_ms=$gmed embree_build_ms=$emed ratio=$(awk -v a="$gmed" -v b="$emed" 'BEGIN{printf "%.2f", a/b}')"
done
