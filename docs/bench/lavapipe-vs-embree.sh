#!/usr/bin/env bash
# gridtrace on lavapipe against Embree 3 on the same two cores, in one sitting: for each mesh of
# ../shared/PEERS.md's Embree table, with its camera (512x512, fov 45), `gridtrace render
# --trace-only` (the device's defaults: nearest hit, t and triangle out, no shading: the work of
# rtcIntersect1) and build/embree_peer (app/embree_peer.cpp: rtcIntersect1 per pixel centre, two
# threads), alternating, ROUNDS rounds. Needs libembree-dev installed before configuring (the
# embree_peer target is built only then). Prints one line per run:
#   bash docs/bench/lavapipe-vs-embree.sh [ROUNDS] > docs/bench/DATE-lavapipe-vs-embree.log
S=${GT_ASSETS:-../shared/assets}; ROUNDS=${1:-2}
cases=(
  "bunny.obj|--eye -0.0168405,0.110154,0.325426 --target -0.0168405,0.110154,-0.001537"
  "bunny_lowres.obj|"
  "teapot.obj|--eye 0.217,1.575,10.7201 --target 0.217,1.575,0"
  "cornell_box.obj|--eye 278,274.4,-975.6678 --target 278,274.4,279.6"
  "sponza_dabrovic.obj|--eye 13.9352,7.37331,0.00148845 --target 0.0072403,7.37331,0.00148845"
)
echo "# $(git rev-parse --short HEAD 2>/dev/null), $(date -u '+%Y-%m-%d %H:%M UTC'), load $(cut -d' ' -f1-3 /proc/loadavg)"
for r in $(seq 1 "$ROUNDS"); do
  for c in "${cases[@]}"; do
    scene=${c%%|*}; cam=${c#*|}
    g=$(./build/gridtrace render --scene "$S/$scene" $cam --res 512x512 --frames 7 --trace-only --out '' 2>&1 | tail -1)
    e=$(./build/embree_peer $cam --frames 7 "$S/$scene" 2>&1 | tail -1)
    gm=$(grep -o 'mrays=[0-9.]*' <<<"$g" | cut -d= -f2); em=$(grep -o 'mrays=[0-9.]*' <<<"$e" | cut -d= -f2)
    echo "round=$r scene=$scene gridtrace_mrays=$gm embree_mrays=$em ratio=$(awk -v a="$gm" -v b="$em" 'BEGIN{printf "%.2f", a/b}') $(grep -o 'grid=[a-z]*\|frame_ms=[0-9.]*' <<<"$g" | tr '\n' ' ')embree_$(grep -o 'frame_ms=[0-9.]*' <<<"$e") $(grep -o 'hits=[0-9.]*' <<<"$e")"
  done
done
