#!/usr/bin/env bash
# Recompute the README's figures (run from the repository root after `make install`; a few
# minutes on 2 cores). Each figure is written by a product command; this script only copies them.
set -euo pipefail
BIN=.venv/bin
OUT=docs/figures
WORK=$(mktemp -d)
mkdir -p "$WORK/fit" "$WORK/sizing" "$WORK/pareto"
trap 'rm -rf "$WORK"' EXIT
export NUMBA_CACHE_DIR=${NUMBA_CACHE_DIR:-$PWD/.numba_cache}

# A record of our own making (examples/tram_record.py): header-less, gravity in z, a stop.
$BIN/python examples/tram_record.py "$WORK/tram.txt" > /dev/null
$BIN/platform-suspension evaluate "$WORK/tram.txt" --columns x,y,z --fs 500 --out "$WORK/tram"
cp "$WORK/tram/psd.png" "$OUT/tram_psd.png"

# An MR damper identified from the shared SD-1000 test (NEES-2012-1158).
DATA=${DAMPER_TEST:-../shared/data/sd1000_white_noise_test.csv}
$BIN/platform-suspension damper identify "$DATA" --model bouc-wen --out "$WORK/sd1000_identified.toml" \
    --figures "$WORK/fit" --seed 0
cp "$(ls "$WORK"/fit/*.png | head -n 1)" "$OUT/identification_fit.png"

# The damper size the study's platform needs.
$BIN/platform-suspension damper sizing --direction x --out "$WORK/sizing"
cp "$WORK/sizing/damper_sizing_x.png" "$OUT/damper_sizing_x.png"

# The comfort-travel trade-off of the three suspensions in x.
$BIN/platform-suspension pareto --suspension all --direction x --out "$WORK/pareto"
cp "$WORK/pareto/pareto_x.png" "$OUT/pareto_x.png"

# The seat on ISO 7096 class EM6 (its H1 transmissibility with its transfer function).
$BIN/platform-suspension simulate --platform seat --excitation EM6 --highpass 0 --figures "$WORK/seat_em6" > /dev/null
cp "$WORK/seat_em6/seat_seat_transmissibility.png" "$OUT/seat_em6_transmissibility.png"

# The packaged seat study and the operator's day on the embedded record.
$BIN/platform-suspension study run seat --out "$WORK/seat_study" > /dev/null
cp "$WORK/seat_study/seat_figures/transmissibility_z.png" "$OUT/seat_transmissibility_z.png"
$BIN/platform-suspension operator --out "$WORK/operator" > /dev/null
cp "$WORK/operator/operator.png" "$OUT/operator.png"
