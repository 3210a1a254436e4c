#!/usr/bin/env bash
# GPU benchmark in one command (issue 5): builds the release example and
# runs 2D and 3D dam breaks (WCSPH, and DFSPH: dam-break-2d-dfsph,
# bowl-3d-dfsph) at 1e5, 1e6 and 4e6 particles on the first
# Vulkan adapter, printing its name, ms per step and particle-steps/s.
# Within 8 minutes on a real GPU (most of it the build). Output also goes to
# $OUT/gpu-bench.txt when OUT is set (the device tool's results folder).
set -euo pipefail
cd "$(dirname "$0")/.."
if ! command -v cargo >/dev/null 2>&1; then
    echo "cargo is not installed on this machine" >&2
    exit 1
fi
log="${OUT:-/tmp}/gpu-bench.txt"
if [ "$#" -eq 0 ]; then
    set -- 1e5 1e6 4e6
fi
{
    nvidia-smi --query-gpu=name,driver_version,memory.total --format=csv,noheader 2>/dev/null || true
    cargo build --release --example gpu_bench 2>&1 | tail -n 2
    ./target/release/examples/gpu_bench "$@"
} 2>&1 | tee "$log"
