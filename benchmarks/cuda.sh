#!/usr/bin/env bash
# The training benchmark on a GPU, beside the same machine's CPU, on a machine
# that has its own CUDA torch and no internet:
#
#   python tools/wheelhouse.py --have tools/cuda_image_packages.txt --out .whl   # here: ~5 MiB, 10 s
#   bash benchmarks/cuda.sh [OUT_DIR]                                            # there, in the repo root
#
# Installs the wheels in .whl into a scratch folder (no index, no deps: the machine's own torch,
# numpy, numba, ... serve), writes what it sees to machine.txt, then runs
# `benchmarks/train.py --experiment paper` with device=cuda and device=cpu (all cores), each
# under a time limit, logging to train_<device>.log, and gathers their last lines in summary.txt.
# OUT_DIR defaults to $OUT, else outputs/cuda. Knobs (environment): PYTHON (python3), DEVICES
# ("cuda cpu"), FRAMES_CUDA (3000), FRAMES_CPU (1000), LIMIT_S (240 per device, then 20 s more
# before a kill: the whole stays inside a 600 s command limit).
set -uo pipefail
PYTHON=${PYTHON:-python3}
DEVICES=${DEVICES:-cuda cpu}
LIMIT_S=${LIMIT_S:-240}
out=${1:-${OUT:-outputs/cuda}}
mkdir -p "$out"
if ! compgen -G ".whl/*.whl" > /dev/null; then
    echo "no wheels in .whl/: run 'python tools/wheelhouse.py --have tools/cuda_image_packages.txt --out .whl' first" >&2
    exit 2
fi
site=$(mktemp -d)
trap 'rm -rf "$site"' EXIT
"$PYTHON" -m pip install -q --no-index --no-deps --no-compile --target "$site" .whl/*.whl || exit 1
export PYTHONPATH="$site:$PWD" PYTHONUNBUFFERED=1

{
    date -u +%FT%TZ
    echo "git: $(git rev-parse --short HEAD 2>/dev/null || echo unknown)"
    echo "cpus: $(nproc)"
    nvidia-smi --query-gpu=name,memory.total,driver_version --format=csv,noheader 2>/dev/null || echo "gpu: none seen by nvidia-smi"
    "$PYTHON" -c 'import sys, torch, torchrl, tensordict
print("python", sys.version.split()[0], "torch", torch.__version__, "torchrl", torchrl.__version__, "tensordict", tensordict.__version__)
print("cuda", torch.cuda.is_available(), torch.cuda.get_device_name(0) if torch.cuda.is_available() else "")'
} 2>&1 | tee "$out/machine.txt"

status=0
for device in $DEVICES; do
    if [ "$device" = cuda ]; then frames=${FRAMES_CUDA:-3000}; threads=2; else frames=${FRAMES_CPU:-1000}; threads=$(nproc); fi
    echo "== device=$device frames=$frames torch_threads=$threads (limit ${LIMIT_S} s)" | tee "$out/train_$device.log"
    start=$(date +%s)
    timeout -k 20 "$LIMIT_S" "$PYTHON" benchmarks/train.py --experiment paper --frames "$frames" \
        "device=$device" "torch_threads=$threads" 2>&1 | tee -a "$out/train_$device.log"
    rc=${PIPESTATUS[0]}
    echo "device=$device rc=$rc wall_s=$(( $(date +%s) - start ))" | tee -a "$out/train_$device.log"
    [ "$rc" -eq 0 ] || status=1
done
grep -h -E "^(experiment=|device=)" "$out"/train_*.log | tee "$out/summary.txt"
exit $status
