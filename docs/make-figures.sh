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

# docs/illumination.md: every built-in illumination model in flat, Gouraud and
# Phong on a coarse (8) and a fine (32 segment) sphere, with the exact render.
for model in $($S models --json | sed -n 's/^    "name": "\(.*\)",$/\1/p'); do
  case "$model" in
    oren-nayar) P="--param sigma=0.5" ;;
    cook-torrance) P="--param roughness=0.3" ;;
    *) P="" ;;
  esac
  $S compare --shape sphere:0,0,0,1 --levels 8,32 --modes flat,gouraud,phong --lighting "$model" $P $LOOK \
    --size 120x90 --no-heatmaps --title "$model: coarse (8) and fine (32 segments)" -o "$OUT/models_$model.png"
done

# Speed against accuracy: the sweep and its charts.
mkdir -p "$BENCH_OUT"
$S bench --preset docs --threads "$BENCH_THREADS" --out "$BENCH_OUT" | tee "$BENCH_OUT/summary.txt"
cp "$BENCH_OUT/error_vs_time.svg" "$OUT/speed_error_vs_time.svg"
cp "$BENCH_OUT/error_vs_triangles.svg" "$OUT/speed_error_vs_triangles.svg"
cp "$BENCH_OUT/time_vs_triangles.svg" "$OUT/speed_time_vs_triangles.svg"
cp "$BENCH_OUT/highlight_error_vs_triangles.svg" "$OUT/speed_highlight_vs_triangles.svg"

# Model no more than a scene needs (docs/budget.md): `shadelab budget` on the
# sphere, the torus, a diffuse-only and a tight-highlight scene and, where
# ../shared/models exists, Spot; one JSON per case in $BUDGET_OUT and one
# markdown table, docs/budget-results.md. Exit 1 (nothing meets the target)
# is a result here, not a failure.
BUDGET_OUT=${BUDGET_OUT:-build/budget-docs}
mkdir -p "$BUDGET_OUT"
BUDGET_TABLE=docs/budget-results.md
printf '%s\n\n%s\n%s\n' "Generated by docs/make-figures.sh ($(date -u +%Y-%m-%d), timed under whatever load the machine had; $BENCH_THREADS thread(s))." \
  "| case | target | recommended | runner-up | flat | Gouraud | Phong |" "|---|---|---|---|---|---|---|" > "$BUDGET_TABLE"
budget_case() {  # NAME "LABEL" ARGS...: one budget run, one table row
  name=$1 label=$2
  shift 2
  $S budget "$@" --threads "$BENCH_THREADS" -q --json "$BUDGET_OUT/$name.json" > "$BUDGET_OUT/$name.txt" || [ $? -eq 1 ]
  jq -r --arg title "$label" '
    def cell: if .chosen == null then "not reached (best \(.best_error * 1e5 | round / 1e5))"
      else "\(if .chosen.level != null then "L\(.chosen.level), " else "" end)\(.chosen.triangles) tris\(if .chosen.area_samples != null then ", \(.chosen.area_samples)² samples" else "" end), \(.chosen.ms_median * 100 | round / 100) ms" end;
    ([.per_mode[] | select(.chosen != null)] | sort_by(.chosen.ms_median)) as $ok
    | (.per_mode | map({key: .mode, value: cell}) | from_entries) as $c
    | "| \($title) | \(.target.metric) \(.target.value) (\(.target.region)) | \(if $ok[0] then $ok[0].mode else "none" end) | \(if $ok[1] then $ok[1].mode else "-" end) | \($c.flat // "-") | \($c.gouraud // "-") | \($c.phong // "-") |"
  ' "$BUDGET_OUT/$name.json" >> "$BUDGET_TABLE"
}
for t in 0.01 0.001; do
  for region in union common; do
    budget_case "sphere_${t}_$region" "sphere" --shape sphere:0,0,0,1 --target-rmse "$t" --region "$region"
    budget_case "torus_${t}_$region" "torus" --shape torus:0,0,0,1,0.35 --target-rmse "$t" --region "$region"
    budget_case "diffuse_${t}_$region" "sphere, diffuse only (k_s = 0)" --shape sphere:0,0,0,1 --ks 0,0,0 --target-rmse "$t" --region "$region"
  done
done
# The crossover: the same sphere, common region, RMSE 0.002, as the highlight sharpens.
for ks_m in 0:40 0.1:40 0.3:40 0.6:40 0.6:200; do
  ks=${ks_m%:*} m=${ks_m#*:}
  budget_case "crossover_ks${ks}_m$m" "sphere, k_s = $ks, m = $m" --shape sphere:0,0,0,1 --ks "$ks,$ks,$ks" --shininess "$m" \
    --target-rmse 0.002 --region common
done
budget_case "sphere_area" "sphere, area key light" --shape sphere:0,0,0,1 --target-rmse 0.002 --region common \
  --light area:3,4,5:1.5,0,-0.9:0,1.5,0:1,1,1 --light dir:-1,-0.2,0.3:0.2,0.2,0.4 --reference-samples 12
$S budget --shape sphere:0,0,0,1 --target-rmse 0.002 --region common --threads "$BENCH_THREADS" -q --chart "$OUT/budget_sphere.svg" \
  > "$BUDGET_OUT/sphere_chart.txt"
# docs/models.md: every shared model rendered with no flags (skips itself
# when ../shared/models is absent).
SHADELAB="$S" sh docs/make-model-gallery.sh

# Optional: real models, only where ../shared/models exists (public-domain Spot).
SHARED=../shared/models
if [ -f "$SHARED/spot/spot_triangulated.obj" ]; then
  budget_case "spot_0.03" "Spot (5856 triangles, LOD ladder)" "$SHARED/spot/spot_triangulated.obj" --target-rmse 0.03 --region common
  budget_case "spot_0.015" "Spot (5856 triangles, LOD ladder)" "$SHARED/spot/spot_triangulated.obj" --target-rmse 0.015 --region common
  $S budget "$SHARED/spot/spot_triangulated.obj" --target-rmse 0.03 --region common --threads "$BENCH_THREADS" -q \
    --chart "$OUT/budget_spot.svg" --write-mesh "$BUDGET_OUT/spot_recommended.obj" > "$BUDGET_OUT/spot_chart.txt"
fi
if [ -f "$SHARED/stanford-bunny/stanford-bunny.obj" ]; then
  for t in 0.02 0.01; do
    budget_case "bunny_$t" "bunny (69451 triangles, LOD ladder)" "$SHARED/stanford-bunny/stanford-bunny.obj" --target-rmse "$t" --region common
  done
fi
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
