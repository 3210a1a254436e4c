#!/usr/bin/env bash
# Runs the fuzz targets in fuzz/ (cargo-fuzz, libFuzzer) for a given time
# each, from the checked-in corpus, and keeps what they find:
#
#   scripts/fuzz.sh [SECONDS] [TARGET...]     (default: 60 s, every target)
#
# Targets: scene (a scene file with --set lines, through validation and a
# first step), overrides (--set lines on every built-in scene), checkpoint
# (the checkpoint reader). With a nightly toolchain it fuzzes with
# AddressSanitizer; on stable it uses `--sanitizer none`. New inputs that
# reach new code go to fuzz/corpus/TARGET/; a crash is saved under
# fuzz/artifacts/TARGET/ and the script exits non-zero: check it in as a
# reproducer (fuzz/reproducers/TARGET/) with the fix.
#
# Needs cargo-fuzz: cargo install cargo-fuzz --locked
set -euo pipefail
cd "$(dirname "$0")/../fuzz"

seconds="${1:-60}"
shift || true
targets=("$@")
if [ "${#targets[@]}" -eq 0 ]; then
    targets=(scene overrides checkpoint)
fi

if ! cargo fuzz --version >/dev/null 2>&1; then
    echo "cargo-fuzz is missing: cargo install cargo-fuzz --locked" >&2
    exit 2
fi
if rustup run nightly rustc --version >/dev/null 2>&1; then
    run=(cargo +nightly fuzz run)
else
    echo "no nightly toolchain: fuzzing without a sanitizer" >&2
    run=(cargo fuzz run --sanitizer none)
fi

status=0
for t in "${targets[@]}"; do
    mkdir -p "corpus/$t" "artifacts/$t"
    echo "== $t: ${seconds} s"
    # The reproducers run first: each must pass before new inputs are
    # sought.
    if [ -d "reproducers/$t" ] && [ -n "$(ls -A "reproducers/$t")" ]; then
        "${run[@]}" "$t" "reproducers/$t"/* -- -runs=0 || status=1
    fi
    "${run[@]}" "$t" "corpus/$t" -- -max_total_time="$seconds" -timeout=20 -rss_limit_mb=4096 \
        || status=1
done
exit "$status"
