#!/bin/sh
# Regenerates every figure under docs/images from the repository's own models
# (and meshes it generates) with the built binary. Run from the repository
# root after building:
#   sh docs/make-figures.sh            (or SHADELAB=path/to/shadelab sh docs/make-figures.sh)
# It also runs the speed/accuracy sweep (`shadelab bench --preset docs`,
# about 15 s) into $BENCH_OUT (default build/bench-docs) and copies its charts
# here; the numbers quoted in docs/speed-vs-accuracy.md come from that run's
# results.csv and stdout. BENCH_THREADS (default 1) is its thread count: one
# thread is the least disturbed by other load on a shared machine.
# When ../shared/models exists, figures of real scanned models are added too
# (docs/images/shared_*.png); nothing else depends on that folder.
set -eu
S=${SHADELAB:-build/src/shadelab}
OUT=docs/images
BENCH_OUT=${BENCH_OUT:-build/bench-docs}
BENCH_THREADS=${BENCH_THREADS:-1}
TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT
mkdir -p "$OUT"
LOOK="--eye 0,0.9,2.6 --target 0,0,0 --kd 0.8,0.3,0.2 --ks 0.6,0.6,0.6 --shininess 40
  --light point:3,4,5:1,1,1 --light dir:-1,-0.2,0.3:0.2,0.2,0.4"
SCENE="--size 240x180 $LOOK"

# README: the lecture's build-up: unlit mask, ambient, + diffuse, + specular.
$S render models/torus_32x16.obj $SCENE --mode mask -o "$OUT/buildup_0_mask.png"
$S render models/torus_32x16.obj $SCENE --terms ambient -o "$OUT/buildup_1_ambient.png"
$S render models/torus_32x16.obj $SCENE --terms ambient,diffuse -o "$OUT/buildup_2_diffuse.png"
$S render models/torus_32x16.obj $SCENE -o "$OUT/buildup_3_specular.png"

# README: interpolation strategies on a coarse sphere. (Explicit clipping
# planes: with --eye, `render --shape` would otherwise keep the planes of its
# default framing, which is farther away.)
for mode in flat gouraud phong; do
  $S render models/sphere_16x8.obj $SCENE --mode "$mode" -o "$OUT/coarse_$mode.png"
done
$S render --shape sphere:0,0,0,1 $SCENE --near 0.1 --far 100 -o "$OUT/coarse_exact.png"

# Gallery (docs/gallery.md): labelled contact sheets made by `shadelab compare`.
# 1. The lecture's sequence on a model and on a coarser generated one.
$S gen torus --major 1 --minor 0.3 --major-segments 16 --minor-segments 8 -o "$TMP/torus_16x8.obj" 2>/dev/null
$S compare models/torus_32x16.obj --terms-sequence --modes phong $LOOK --size 180x135 --ssaa 2 \
  --title "The lecture's build-up (Phong)" -o "$OUT/gallery_buildup_torus.png"
$S compare models/sphere_32x16.obj --terms-sequence --modes gouraud $LOOK --size 180x135 --ssaa 2 \
  --title "The same build-up, Gouraud, 960 triangles" -o "$OUT/gallery_buildup_sphere.png"
# 2. Several lights: three coloured point lights on a coarse (256-triangle) torus, every mode.
$S compare "$TMP/torus_16x8.obj" --size 180x135 --eye 0,0.9,2.6 --target 0,0,0 \
  --ka 0.05,0.05,0.05 --kd 0.45,0.45,0.45 --ks 0.8,0.8,0.8 --shininess 80 \
  --light point:3,2,3:1,0.15,0.15 --light point:-3,2,3:0.15,1,0.15 --light point:0,4,1:0.2,0.3,1 \
  --ssaa 2 --title "Three coloured lights, three highlights" -o "$OUT/gallery_lights.png"
# 3. Gouraud against Phong against the exact sphere, coarse and fine, with error heatmaps.
$S compare --shape sphere:0,0,0,1 --levels 16 --modes gouraud,phong $LOOK --size 160x120 --title "Coarse: 224 triangles" \
  -o "$OUT/gallery_coarse.png"
$S compare --shape sphere:0,0,0,1 --levels 64 --modes gouraud,phong $LOOK --size 160x120 --title "Fine: 3968 triangles" \
  -o "$OUT/gallery_fine.png"
# 4. The missing highlight: a sharp highlight (m = 100) inside the faces of a 48-triangle sphere.
$S compare --shape sphere:0,0,0,1 --levels 8 --modes gouraud,phong --size 160x120 --eye 0,0,3 --target 0,0,0 \
  --kd 0.8,0.3,0.2 --ks 0.6,0.6,0.6 --shininess 100 --light point:3,4,5:1,1,1 --light dir:-1,-0.2,0.3:0.2,0.2,0.4 \
  --title "The missing highlight" -o "$OUT/gallery_missing_highlight.png"

# Speed against accuracy: the sweep and its charts.
mkdir -p "$BENCH_OUT"
$S bench --preset docs --threads "$BENCH_THREADS" --out "$BENCH_OUT" | tee "$BENCH_OUT/summary.txt"
cp "$BENCH_OUT/error_vs_time.svg" "$OUT/speed_error_vs_time.svg"
cp "$BENCH_OUT/error_vs_triangles.svg" "$OUT/speed_error_vs_triangles.svg"
cp "$BENCH_OUT/time_vs_triangles.svg" "$OUT/speed_time_vs_triangles.svg"
cp "$BENCH_OUT/highlight_error_vs_triangles.svg" "$OUT/speed_highlight_vs_triangles.svg"

# docs/models.md: every shared model rendered with no flags (skips itself
# when ../shared/models is absent).
SHADELAB="$S" sh docs/make-model-gallery.sh

# Optional: real models, only where ../shared/models exists (public-domain Spot).
SHARED=../shared/models
if [ -f "$SHARED/spot/spot_control_mesh.obj" ] && [ -f "$SHARED/spot/spot_triangulated.obj" ]; then
  SPOT="--eye 2.2,0.9,-2.6 --target 0,0.15,0"
  $S compare "$SHARED/spot/spot_control_mesh.obj" "$SHARED/spot/spot_triangulated.obj" --size 180x135 $SPOT \
    --kd 0.8,0.3,0.2 --ks 0.6,0.6,0.6 --shininess 40 --ssaa 2 --title "Spot: coarse and fine" \
    -o "$OUT/shared_spot_modes.png"
  $S compare "$SHARED/spot/spot_triangulated.obj" --terms-sequence --modes phong --size 180x135 $SPOT \
    --kd 0.8,0.3,0.2 --ks 0.6,0.6,0.6 --shininess 40 --ssaa 2 --title "Spot: the build-up" \
    -o "$OUT/shared_spot_buildup.png"
fi

# The stability studies' figures, tables and JSON (docs/stability.md).
$S study all --threads 1 --out "$OUT/stability"
