#!/usr/bin/env bash
# One training leg on a lent accelerator machine, in one command (see DEVELOPERS.md, "Training legs").
#
# The machine has PyTorch, onnx, onnxruntime, OpenCV, NumPy, PyYAML and tqdm, but not PyBullet,
# so it cannot render: the data comes as a pack made here beforehand and carried
#   trolleybot dataset pack data/trolleys --out data/packed --limit train=2400 val=200 test=0 unseen_family=150 --quality 80
# Run from the repository root (the device tool's working directory):
#   bash perception/umcp/device_leg.sh [MINUTES] [DATA]
# (DEVICE=cpu runs the same steps without a GPU: how the script itself is tested.)
# It installs this checkout without dependencies into /tmp/site, trains from
# models/umcp_weights.pt on CUDA for MINUTES (default 7), exports and evaluates, and leaves in
# $OUT (default out/device): weights.pt, umcp.onnx, log.csv, evaluate.json, evaluate.md, leg.log.
set -euo pipefail
minutes="${1:-7}"
data="$(realpath "${2:-data/packed}")"
repo="$(pwd)"
out="${OUT:-$repo/out/device}"
device="${DEVICE:-cuda}"
mkdir -p "$out"
export PYTHONUNBUFFERED=1
python3 -m pip install -q --no-deps --no-build-isolation --no-compile --target /tmp/site "$repo" > /dev/null
export PYTHONPATH=/tmp/site
cd /tmp  # not the repository root: its trolleybot/ folder would shadow the installed package
{ nvidia-smi --query-gpu=name,memory.total --format=csv,noheader 2> /dev/null || echo "no GPU"; } | tee "$out/leg.log"
workers=$(( $(nproc --all) - 2 ))  # augmentation outruns one core per GPU step; leave two for the rest
workers=$(( workers > 0 ? workers : 0 ))
python3 -m trolleybot.cli train --data "$data" --out /tmp/run --warm-start "$repo/models/umcp_weights.pt" \
  --device "$device" --workers "$workers" --input "${INPUT:-384x288}" --batch "${BATCH:-64}" --lr 2e-3 --stage1-epochs 1000 --stage2-epochs 1000 --patience 1000 \
  --time-budget-min "$minutes" --export "$out/umcp.onnx" --quiet 2>&1 | tee -a "$out/leg.log"
cp /tmp/run/weights.pt /tmp/run/log.csv "$out/"
python3 -m trolleybot.cli evaluate --data "$data" --model "$out/umcp.onnx" --split val --out /tmp/eval 2>&1 | tee -a "$out/leg.log"
cp /tmp/eval/evaluate.json /tmp/eval/evaluate.md "$out/"
