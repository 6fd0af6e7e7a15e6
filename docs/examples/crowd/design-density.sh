#!/usr/bin/env bash
# The design-density study of docs/crowds.md ("Design densities: TC3–TC5 on two decks"): for
# HiVoSS traffic classes TC3, TC4 and TC5 on the 50 m deck (deck-50m.toml) and on the 100 m
# three-span deck (its modal file, deck-100m-modal/), a Monte Carlo of 100 realisations in PBI
# and MF (the peak distributions plotted), the HiVoSS hand result (`pbi check --guideline
# hivoss`) and the standing crowd's modes at the fullest instant of realisation 0 (the
# dense_crowd example). Writes OUT/<case>/ and OUT/summary.csv, and the figures into
# docs/figures/crowd/design/.
#   bash docs/examples/crowd/design-density.sh [OUT]      (from the repository's root)
set -euo pipefail
out="${1:-target/design-density}"
mkdir -p "$out" docs/figures/crowd/design
cargo build --release -p pbi-cli -p pbi-study --example dense_crowd
pbi=target/release/pbi
for case in dense-tc3 dense-tc4 dense-tc5 dense-100m-tc3 dense-100m-tc4 dense-100m-tc5; do
    scenario="docs/examples/crowd/$case.toml"
    class="TC${case: -1}"
    start=$(date +%s.%N)
    "$pbi" run "$scenario" --models pbi,mf --quiet --out "$out/$case" --plot "$out/$case/figures"
    end=$(date +%s.%N)
    echo "$case: Monte Carlo $(echo "$end - $start" | bc) s" | tee "$out/$case/time.txt"
    "$pbi" check "$scenario" --guideline hivoss --width-m 2.5 --traffic-class "$class" --json \
        > "$out/$case/hivoss.json"
    target/release/examples/dense_crowd "$scenario" > "$out/$case/standing.txt"
    cp "$out/$case/figures/monte-carlo-peak.png" "docs/figures/crowd/design/$case-peak.png"
    cp "$out/$case/figures/monte-carlo-peak.svg" "docs/figures/crowd/design/$case-peak.svg"
done
python3 - "$out" <<'PY'
import json, sys, pathlib
out = pathlib.Path(sys.argv[1])
rows = ["case,model,walkers_mean,peak_mean_m_s2,peak_sd_m_s2,peak_p95_m_s2,peak_max_m_s2,hivoss_m_s2"]
for case in sorted(p.name for p in out.iterdir() if p.is_dir()):
    mc = json.loads((out / case / "monte-carlo.json").read_text())
    hv = json.loads((out / case / "hivoss.json").read_text())
    hand = max(c["peak_accel_m_s2"] for c in hv["report"]["checks"] if c.get("peak_accel_m_s2") is not None)
    for m in mc["models"]:
        s = m["statistics"]
        p = s["peak_accel_m_s2"]
        rows.append(f'{case},{m["model"]},{s["walkers"]["mean"]:.1f},{p["mean"]:.4f},{p["sd"]:.4f},'
                    f'{p["p95"]:.4f},{p["max"]:.4f},{hand:.4f}')
(out / "summary.csv").write_text("\n".join(rows) + "\n")
print("\n".join(rows))
PY
