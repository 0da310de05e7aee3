#!/usr/bin/env bash
# Regenerates the README's pictures (docs/*.svg) and docs/sweep.csv, from the project root
# or anywhere:  bash docs/pictures.sh
set -euo pipefail
cd "$(dirname "$0")/.."
cargo build --release --quiet
bin=${CARGO_TARGET_DIR:-target}/release/trigrasp
"$bin" render scenarios/paper-fig8a.toml --output docs/fig8a.svg
"$bin" render scenarios/paper-fig8a.toml --grasp fig7b-kind --output docs/fig7b-kind.svg
"$bin" render scenarios/paper-fig8a.toml --regions --output docs/fig8a-regions.svg
# critical.csv (2.5 MB for 100,000 grasps) stays in target/sweep.
"$bin" sweep scenarios/paper-trapezoid.toml --half-angles 1:45:1 --grasps 100000 \
  --output target/sweep --force
cp target/sweep/sweep.csv target/sweep/fc_fraction.svg target/sweep/measures.svg docs/
# The breaking-load calibration (about 4 s on 2 cores).
"$bin" calibrate scenarios/paper-trapezoid.toml --grasps 200 --directions 8 \
  --output target/calibrate --force
cp target/calibrate/calibration.svg docs/
