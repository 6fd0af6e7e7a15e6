#!/usr/bin/env bash
# Fuzz every reader: `fuzz/run.sh [SECONDS_PER_TARGET] [TARGET...]` (default 600 s, all).
# Installs the nightly toolchain and cargo-fuzz when missing (rustup and crates.io only).
# A crash is written to fuzz/artifacts/TARGET/; after fixing it, copy the input into
# fuzz/regressions/TARGET/ so that `cargo test -p pbi-study` replays it on stable.
set -euo pipefail
cd "$(dirname "$0")"
seconds="${1:-600}"
shift || true
targets=("$@")
if [ ${#targets[@]} -eq 0 ]; then
    targets=(scenario bridge sweep_file measured_csv heel_strikes imu_trial matrix_market modal_csv)
fi
rustup toolchain list | grep -q '^nightly' || rustup toolchain install nightly --profile minimal
command -v cargo-fuzz >/dev/null || cargo install cargo-fuzz --locked
for t in "${targets[@]}"; do
    mkdir -p "corpus/$t"
    # Seeds: the project's own files of this kind, and what was found before.
    cp -n seeds/"$t"/* regressions/"$t"/* "corpus/$t/" 2>/dev/null || true
    echo "== $t: ${seconds} s"
    cargo +nightly fuzz run "$t" "corpus/$t" -- \
        -max_total_time="$seconds" -timeout=20 -rss_limit_mb=4096 -max_len=65536 \
        -print_final_stats=1 2>&1 | tail -n 12
done
