#!/bin/sh
# Regenerates every figure under docs/images from the repository's own models
# with the built binary. Run from the repository root after building:
#   sh docs/make-figures.sh            (or SHADELAB=path/to/shadelab sh docs/make-figures.sh)
set -eu
S=${SHADELAB:-build/src/shadelab}
OUT=docs/images
mkdir -p "$OUT"
SCENE="--size 240x180 --eye 0,0.9,2.6 --target 0,0,0 --kd 0.8,0.3,0.2 --ks 0.6,0.6,0.6 --shininess 40
  --light point:3,4,5:1,1,1 --light dir:-1,-0.2,0.3:0.2,0.2,0.4"

# The lecture's build-up: unlit mask, ambient, + diffuse, + specular.
$S render models/torus_32x16.obj $SCENE --mode mask -o "$OUT/buildup_0_mask.png"
$S render models/torus_32x16.obj $SCENE --terms ambient -o "$OUT/buildup_1_ambient.png"
$S render models/torus_32x16.obj $SCENE --terms ambient,diffuse -o "$OUT/buildup_2_diffuse.png"
$S render models/torus_32x16.obj $SCENE -o "$OUT/buildup_3_specular.png"

# Interpolation strategies on a coarse sphere.
for mode in flat gouraud phong; do
  $S render models/sphere_16x8.obj $SCENE --mode "$mode" -o "$OUT/coarse_$mode.png"
done
$S render --shape sphere:0,0,0,1 $SCENE -o "$OUT/coarse_exact.png"
