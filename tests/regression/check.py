#!/usr/bin/env python3
"""Output regression of the `pbi` binary: every command on the fixtures and the docs' examples.

Each case runs the release binary, and records its exit code, its stdout and stderr, and every
file it writes. `expected/<case>/` holds what the last deliberate change of an output produced.

    python3 tests/regression/check.py            # compare (numbers to 1e-9 relative)
    python3 tests/regression/check.py --exact    # compare byte for byte (same machine)
    python3 tests/regression/check.py --record   # rewrite expected/ (a deliberate change)

Text is compared token by token: words exactly, numbers to a relative 1e-9 (or an absolute 1e-12
of the largest number in the file, or one unit in the last printed digit), because
floating-point results may differ in the last bits on another processor (other SIMD kernels). A file larger than 64 KiB is stored as its digest and
a fingerprint (line count, and per column of numbers the sum and the sum of magnitudes), which is
compared with the same tolerance; PNG images are compared by digest with `--exact` only.
"""

import argparse
import difflib
import hashlib
import json
import math
import os
import re
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
EXPECTED = Path(__file__).resolve().parent / "expected"
BIG = 64 * 1024
REL = 1e-9

# (case name, arguments; `{out}` is the case's scratch folder, `{tmp}` the run's shared one).
CASES = [
    ("run-default", ["run"]),
    ("run-default-json", ["run", "--json"]),
    ("run-all-out", ["run", "--model", "all", "--out", "{out}"]),
    ("run-all-plot", ["run", "--model", "all", "--plot", "{out}"]),
    ("run-paper-beam-file", ["run", "fixtures/bridges/paper-beam.toml"]),
    ("modes-default", ["modes"]),
    ("modes-json-pedestrian", ["modes", "--json", "--pedestrian", "SB", "--modes", "3"]),
    ("modes-update", ["modes", "fixtures/bridges/paper-beam.toml", "--update"]),
    ("export-default", ["export", "--out", "{out}"]),
    ("modes-two-span", ["modes", "docs/examples/two-span/deck.toml"]),
    ("run-dampers-all-models", ["run", "docs/examples/dampers/scenario.toml", "--models", "all"]),
    ("check-hivoss-models", ["check", "--guideline", "hivoss", "--width-m", "2",
                             "--traffic-class", "TC3", "--models"]),
    ("check-uk-na-two-span-json", ["check", "docs/examples/two-span/scenario-vertical.toml",
                                   "--guideline", "uk-na", "--width-m", "2.5",
                                   "--bridge-class", "C", "--k1", "0.8", "--json"]),
    ("check-example-models-plot", ["check", "docs/examples/check/two-span.toml", "--models",
                                   "--plot", "{out}"]),
    ("check-setra", ["check", "--guideline", "setra", "--setra-class", "I",
                              "--width-m", "2"]),
    ("check-iso10137-models", ["check", "--guideline", "iso10137", "--models"]),
    ("check-dg11-indoor", ["check", "docs/examples/two-span/scenario-vertical.toml",
                           "--guideline", "aisc-dg11", "--exposure", "indoor"]),
    ("modes-two-span-vertical", ["modes", "docs/examples/two-span/deck-vertical.toml"]),
    ("run-two-span", ["run", "docs/examples/two-span/scenario.toml", "--model", "all"]),
    ("run-two-span-plot", ["run", "docs/examples/two-span/scenario.toml", "--model", "all",
                           "--plot", "{out}"]),
    ("run-two-span-vertical", ["run", "docs/examples/two-span/scenario-vertical.toml",
                               "--model", "all", "--json"]),
    ("run-crowd-group", ["run", "docs/examples/crowd/group.toml", "--model", "all",
                         "--out", "{out}"]),
    ("run-crowd-stream-mc", ["run", "docs/examples/crowd/stream.toml", "--model", "pbi",
                             "--realisations", "4", "--seed", "3", "--out", "{out}"]),
    ("run-crowd-stream-mc-plot", ["run", "docs/examples/crowd/stream.toml", "--model", "mf",
                                  "--realisations", "6", "--plot", "{out}"]),
    ("run-points-wb", ["run", "tests/regression/inputs/points-wb.toml", "--models", "all",
                       "--json", "--out", "{out}"]),
    ("sweep-small", ["sweep", "--ratios", "0.8:1.0:5", "--subjects", "SA,SC", "--quiet",
                     "--out", "{out}", "--plot", "{out}"]),
    ("sweep-campaign-shard", ["sweep", "docs/campaign.toml", "--ratios", "0.9:1.0:3",
                              "--shard", "2/3", "--quiet", "--out", "{out}"]),
    ("sweep-shard-1", ["sweep", "--ratios", "0.85:0.95:3", "--subjects", "SB", "--shard", "1/2",
                       "--quiet", "--out", "{tmp}/shard-1"]),
    ("sweep-shard-2", ["sweep", "--ratios", "0.85:0.95:3", "--subjects", "SB", "--shard", "2/2",
                       "--quiet", "--out", "{tmp}/shard-2"]),
    ("merge", ["merge", "{tmp}/shard-2", "{tmp}/shard-1", "--out", "{out}"]),
    ("mc-shard-1", ["run", "docs/examples/crowd/stream.toml", "--models", "pbi",
                    "--realisations", "4", "--seed", "3", "--shard", "1/2", "--quiet",
                    "--out", "{tmp}/mc-shard-1"]),
    ("mc-shard-2", ["run", "docs/examples/crowd/stream.toml", "--models", "pbi",
                    "--realisations", "4", "--seed", "3", "--shard", "2/2", "--quiet",
                    "--out", "{tmp}/mc-shard-2"]),
    # The same files as run-crowd-stream-mc writes, from its two halves.
    ("mc-merge", ["merge", "{tmp}/mc-shard-2", "{tmp}/mc-shard-1", "--out", "{out}"]),
    ("identify-heel-strikes", ["identify", "fixtures/gait-imu/1-1-segment1.csv", "--mass", "70",
                               "--heel-strikes", "fixtures/gait-imu/1-1-segment1-heel-strikes.csv",
                               "--json"]),
    ("identify-detect", ["identify", "fixtures/gait-imu/1-1-segment1.csv", "--mass", "70",
                         "--detect", "--rule", "set"]),
    ("identify-plot", ["identify", "fixtures/gait-imu/1-1-segment1.csv", "--mass", "70",
                       "--heel-strikes", "fixtures/gait-imu/1-1-segment1-heel-strikes.csv",
                       "--plot", "{out}/identify.svg"]),
    ("identify-plot-dir", ["identify", "fixtures/gait-imu/1-1-segment1.csv", "--mass", "70",
                           "--heel-strikes", "fixtures/gait-imu/1-1-segment1-heel-strikes.csv",
                           "--plot", "{out}"]),
    ("measured-record", ["run", "--model", "mo", "--out", "{tmp}/measured"]),
    ("compare", ["compare", "{tmp}/measured/mo.csv", "--json"]),
    ("compare-lowrate", ["compare", "{tmp}/measured/mo.csv", "--models", "mo,pbi",
                         "--sample-rate-hz", "1024", "--signal", "lowpass:5:2", "--json"]),
    ("compare-plot", ["compare", "{tmp}/measured/mo.csv", "--models", "pbi,mf", "--plot", "{out}"]),
    ("spectrogram", ["spectrogram", "{tmp}/measured/mo.csv", "--band", "1.5:3", "--json"]),
    ("spectrogram-plot", ["spectrogram", "{tmp}/measured/mo.csv", "--plot", "{out}/s.svg"]),
    ("spectrogram-plot-dir", ["spectrogram", "fixtures/gait-imu/1-1-segment1.csv", "--plot", "{out}"]),
    ("error-plot-extension", ["spectrogram", "{tmp}/measured/mo.csv", "--plot", "{out}/s.pdf"]),
    # The lateral model: the walker's coefficients, the critical crowds, walkers in time, checks.
    ("lateral-coefficients-json", ["lateral", "coefficients", "--frequencies", "0.5:1.5:11",
                                   "--pace", "1.4", "--json"]),
    ("lateral-stability-stockton", ["lateral", "stability", "docs/examples/lateral/stockton.toml",
                                    "--curve", "dynsys"]),
    ("lateral-stability-tmds", ["lateral", "stability", "--scenario",
                                "docs/examples/lateral/stockton-tmds.toml"]),
    ("lateral-stability-time-domain", ["lateral", "stability",
                                       "docs/examples/lateral/stockton.toml", "--time-domain",
                                       "--json"]),
    ("run-lateral-tmds", ["run", "--model", "lateral", "docs/examples/lateral/stockton-tmds.toml",
                          "--json", "--out", "{out}"]),
    ("run-lateral-ramp", ["run", "--model", "lateral", "docs/examples/lateral/ramp.toml",
                          "--json"]),
    ("check-lateral-tmds", ["check", "docs/examples/lateral/stockton-tmds.toml", "--guideline",
                            "hivoss", "--width-m", "3", "--traffic-class", "TC3"]),
    ("check-lateral-ramp-models", ["check", "docs/examples/lateral/ramp.toml", "--guideline",
                                   "hivoss", "--width-m", "4", "--traffic-class", "TC1",
                                   "--models", "--json"]),
    # Refusals: the message, the exit code, nothing written.
    ("error-model", ["run", "--model", "pbi,xx"]),
    ("error-missing-file", ["run", "no/such/scenario.toml"]),
    ("error-ratios", ["sweep", "--ratios", "1.1:0.7:3", "--quiet"]),
    ("error-shard", ["sweep", "--shard", "3/2", "--quiet"]),
    ("error-subject", ["modes", "--pedestrian", "SX"]),
    # Keys as the scenario file writes them, whichever model refuses the value.
    ("error-key-mf-modes", ["run", "--models", "all", "tests/regression/inputs/mf-modes.toml"]),
    ("error-key-integrator", ["run", "tests/regression/inputs/rk4-step.toml"]),
    ("error-key-walk", ["run", "tests/regression/inputs/walk-pace.toml"]),
    ("error-key-crowd", ["run", "tests/regression/inputs/crowd-pace.toml"]),
    ("error-identify-rule", ["identify", "fixtures/gait-imu/1-1-segment1.csv", "--mass", "70",
                             "--detect", "--rule", "sometimes"]),
]

NUMBER = re.compile(r"[-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?|NaN|nan|inf|-inf")
TOKEN = re.compile(r"[-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?|\s+|[^\s\d.+-]+|.")


def tokens(text):
    return TOKEN.findall(text)


def as_number(tok):
    try:
        return float(tok)
    except ValueError:
        return None


def fingerprint(text):
    """Line count and, per column of a comma-separated table, sum and sum of magnitudes."""
    lines = text.splitlines()
    cols = {}
    for line in lines:
        for i, field in enumerate(line.split(",")):
            v = as_number(field.strip())
            if v is not None and math.isfinite(v):
                s, a, n = cols.get(i, (0.0, 0.0, 0))
                cols[i] = (s + v, a + abs(v), n + 1)
    body = "".join(f"column {i}: {n} numbers, sum {s!r}, sum of magnitudes {a!r}\n"
                   for i, (s, a, n) in sorted(cols.items()))
    return f"lines {len(lines)}\n" + body


def stored_form(path, clean):
    """What is kept of an output file: its text (scratch paths replaced by `clean`), or digest
    and fingerprint of that text when it is large."""
    data = path.read_bytes()
    if path.suffix == ".png":
        return "png", f"sha256 {hashlib.sha256(data).hexdigest()}\n"
    text = clean(data.decode("utf-8"))
    if path.name == "manifest.json":
        # The files' sizes and hashes follow their last digits, which may differ on another
        # processor; the files themselves are compared, the manifest by its list of names.
        text = re.sub(r'"(bytes|fnv1a)": [^,\n]+', r'"\1": …', text)
    if len(data) > BIG:
        digest = hashlib.sha256(text.encode("utf-8")).hexdigest()
        return "fingerprint", f"sha256 {digest}\n" + fingerprint(text)
    return "text", text


def resolution(tok):
    """One unit in the last printed digit of a number as written (`1.1009` → 1e-4); 0 for an
    integer (counts must match exactly)."""
    if "." not in tok and "e" not in tok.lower():
        return 0.0
    mantissa, _, exponent = tok.lower().partition("e")
    decimals = len(mantissa.partition(".")[2])
    return 10.0 ** (int(exponent or 0) - decimals)


def numbers_close(a, b, scale, last_digit=0.0):
    if math.isnan(a) and math.isnan(b):
        return True
    if math.isinf(a) or math.isinf(b):
        return a == b
    # A value rounded for printing may land on the other side of a rounding boundary when the
    # last bits differ (another processor's kernels): one unit in the last digit is allowed.
    return (abs(a - b) <= REL * max(abs(a), abs(b)) or abs(a - b) <= 1e-12 * scale
            or abs(a - b) <= 1.01 * last_digit)


def texts_match(want, got):
    if want == got:
        return True, ""
    tw, tg = tokens(want), tokens(got)
    if len(tw) != len(tg):
        return False, "token count differs"
    nums = [abs(v) for v in (as_number(t) for t in tw) if v is not None and math.isfinite(v)]
    scale = max(nums, default=1.0)
    for a, b in zip(tw, tg):
        if a == b:
            continue
        x, y = as_number(a), as_number(b)
        unit = max(resolution(a), resolution(b)) if x is not None and y is not None else 0.0
        if x is None or y is None or not numbers_close(x, y, scale, unit):
            return False, f"`{a}` became `{b}`"
    return True, ""


def compare(name, want, got, exact, kind):
    """None when `got` matches `want`, else a message."""
    if want == got:
        return None
    if kind == "png":
        return None if not exact else "PNG differs"
    if exact:
        lines = difflib.unified_diff(want.splitlines(), got.splitlines(), lineterm="", n=1)
        return "\n".join(list(lines)[:20])
    if kind == "fingerprint":
        want, got = want.split("\n", 1)[1], got.split("\n", 1)[1]
    ok, why = texts_match(want, got)
    return None if ok else why


def run_case(pbi, name, args, tmp):
    out = Path(tmp) / "cases" / name
    out.mkdir(parents=True)
    argv = [a.replace("{out}", str(out)).replace("{tmp}", tmp) for a in args]
    proc = subprocess.run([str(pbi)] + argv, cwd=ROOT, capture_output=True, text=True)
    # Paths of the scratch folders would differ from run to run.
    clean = lambda s: s.replace(str(out), "{out}").replace(tmp, "{tmp}")
    result = {
        "status": f"{proc.returncode}\n",
        "stdout": clean(proc.stdout),
        "stderr": clean(proc.stderr),
    }
    kinds = {k: "text" for k in result}
    for path in sorted(p for p in out.rglob("*") if p.is_file()):
        rel = "files/" + str(path.relative_to(out))
        kinds[rel], result[rel] = stored_form(path, clean)
    return result, kinds


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--exact", action="store_true", help="compare byte for byte")
    parser.add_argument("--record", action="store_true", help="rewrite the expected outputs")
    target = Path(os.environ.get("CARGO_TARGET_DIR", ROOT / "target"))
    target = target if target.is_absolute() else ROOT / target
    parser.add_argument("--pbi", default=str(target / "release/pbi"), help="the binary")
    parser.add_argument("cases", nargs="*", help="only these cases (all by default)")
    args = parser.parse_args()
    pbi = Path(args.pbi)
    if not pbi.exists():
        sys.exit(f"no binary at {pbi}: run `cargo build --release -p pbi-cli` first")
    failures = 0
    with tempfile.TemporaryDirectory(prefix="pbi-regression-") as tmp:
        for name, case_args in CASES:
            result, kinds = run_case(pbi, name, case_args, tmp)
            if args.cases and name not in args.cases:
                continue
            folder = EXPECTED / name
            if args.record:
                if folder.exists():
                    shutil.rmtree(folder)
                for key, text in result.items():
                    (folder / key).parent.mkdir(parents=True, exist_ok=True)
                    (folder / key).write_text(text)
                print(f"recorded {name}")
                continue
            stored = {str(p.relative_to(folder)): p.read_text()
                      for p in folder.rglob("*") if p.is_file()} if folder.exists() else {}
            problems = []
            for key in sorted(set(stored) | set(result)):
                if key not in result:
                    problems.append(f"{key}: no longer written")
                elif key not in stored:
                    problems.append(f"{key}: new output")
                else:
                    why = compare(name, stored[key], result[key], args.exact, kinds[key])
                    if why is not None:
                        problems.append(f"{key}: {why}")
            if problems:
                failures += 1
                print(f"FAIL {name}")
                for p in problems:
                    print("    " + p.replace("\n", "\n    "))
            else:
                print(f"ok   {name}")
    if failures:
        sys.exit(f"{failures} of {len(CASES)} cases differ from tests/regression/expected/")
    mode = "byte for byte" if args.exact else f"to {REL:g} relative"
    print(f"all {len(CASES)} cases match tests/regression/expected/ ({mode})")


if __name__ == "__main__":
    main()
