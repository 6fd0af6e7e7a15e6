"""Studies from Python: the same files and numbers as the CLI, the GIL released, Ctrl-C."""

import _thread
import csv
import json
import threading
import time
from pathlib import Path

import numpy as np
import pytest

import pbi
from conftest import ROOT, cli

SWEEP = dict(ratios="0.8:1.0:5", subjects=["SA", "SC"], repetitions=2, seed=7)
SWEEP_FLAGS = ["--ratios", "0.8:1.0:5", "--subjects", "SA,SC", "--repetitions", "2", "--seed", "7"]
STREAM = ROOT / "docs/examples/crowd/stream.toml"


def files(folder: Path) -> dict:
    return {p.name: p.read_bytes() for p in sorted(folder.iterdir())}


def test_a_sweep_writes_the_clis_files_byte_for_byte(tmp_path):
    rows = pbi.sweep(**SWEEP, out=tmp_path / "py")
    cli("sweep", *SWEEP_FLAGS, "--quiet", "--out", str(tmp_path / "cli"))
    assert files(tmp_path / "py") == files(tmp_path / "cli")
    # The DataFrame is sweep.csv: the same columns, the same numbers to the last bit.
    with open(tmp_path / "cli" / "sweep.csv") as f:
        table = list(csv.DictReader(f))
    assert list(rows.columns) == list(table[0].keys())
    assert len(rows) == len(table) == 2 * 11 * 2 * 3
    assert [float(r["peak_accel_m_s2"]) for r in table] == rows["peak_accel_m_s2"].tolist()
    assert rows["frequency_ratio"].dtype == np.float64
    assert rows["nrmse_vs_pbi_percent"].isna().sum() == 2 * 11 * 2  # PBI's own rows
    # Built from columns, not text: the frame pandas reads from sweep.csv, dtypes and all.
    import pandas

    exact = {} if int(pandas.__version__.split(".")[0]) >= 3 else {"float_precision": "round_trip"}
    read = pandas.read_csv(tmp_path / "cli" / "sweep.csv", keep_default_na=False, na_values=[""], **exact)
    pandas.testing.assert_frame_equal(rows, read, check_exact=True)


def test_a_sweep_is_the_same_on_any_number_of_threads():
    one = pbi.sweep(**SWEEP, models="pbi", threads=1)
    two = pbi.sweep(**SWEEP, models="pbi", threads=2)
    assert one.equals(two)


def test_sweep_shards_merge_into_the_whole(tmp_path):
    whole = tmp_path / "whole"
    pbi.sweep(**SWEEP, out=whole)
    for k in (1, 2, 3):
        pbi.sweep(**SWEEP, shard=(k, 3), out=tmp_path / f"s{k}")
    assert pbi.merge([tmp_path / "s3", tmp_path / "s1", tmp_path / "s2"], tmp_path / "m") == "sweep"
    assert files(tmp_path / "m") == files(whole)
    with pytest.raises(pbi.ShardError):
        pbi.merge([tmp_path / "s1", tmp_path / "s2"], tmp_path / "m2")


def test_a_sweep_file_and_its_overrides(tmp_path):
    sweep_file = tmp_path / "sweep.toml"
    sweep_file.write_text('ratios = "0.9:1.0:3"\nmetronome = false\nsubjects = ["SB"]\nmodels = ["pbi"]\n')
    rows = pbi.sweep(sweep_file)
    assert set(rows["subject"]) == {"SB"} and len(rows) == 3
    rows = pbi.sweep(sweep_file, models="pbi,mf", ratios=[0.95])
    assert len(rows) == 2 and set(rows["model"]) == {"pbi", "mf"}


def test_a_monte_carlo_is_the_clis(tmp_path):
    frame = pbi.monte_carlo(STREAM, realisations=4, seed=3, models="pbi,mf", out=tmp_path / "py")
    done = cli("run", str(STREAM), "--realisations", "4", "--seed", "3", "--models", "pbi,mf", "--quiet", "--out", str(tmp_path / "cli"))
    assert files(tmp_path / "py") == files(tmp_path / "cli")
    assert len(frame) == 8
    report = frame.attrs["report"]
    assert report["realisations"] == 4 and [m["model"] for m in report["models"]] == ["pbi", "mf"]
    assert report == json.loads((tmp_path / "cli" / "monte-carlo.json").read_text())
    warned = [line.removeprefix("warning: ") for line in done.stderr.splitlines() if line.startswith("warning: ")]
    assert frame.attrs["warnings"] == warned and any("exceeds g" in w for w in warned)
    peaks = frame[frame["model"] == "pbi"]["peak_accel_m_s2"]
    assert report["models"][0]["statistics"]["peak_accel_m_s2"]["max"] == peaks.max()
    # Shards merge into the same files.
    for k in (1, 2):
        assert pbi.monte_carlo(STREAM, realisations=4, seed=3, models="pbi,mf", shard=(k, 2), out=tmp_path / f"s{k}") is None
    assert pbi.merge([tmp_path / "s1", tmp_path / "s2"], tmp_path / "m") == "monte_carlo"
    assert files(tmp_path / "m") == files(tmp_path / "cli")


def test_the_gil_is_released_while_a_sweep_computes():
    """A Python thread keeps counting while the sweep runs: with the GIL held it would not
    count at all until the sweep returned."""
    counts = []
    done = threading.Event()

    def count():
        n = 0
        while not done.is_set():
            n += 1
            if n % 1000 == 0:
                counts.append(time.perf_counter())

    thread = threading.Thread(target=count)
    thread.start()
    try:
        start = time.perf_counter()
        pbi.sweep(ratios="0.7:1.1:41", threads=1)
        end = time.perf_counter()
    finally:
        done.set()
        thread.join()
    during = [t for t in counts if start < t < end]
    assert end - start > 0.3, "the sweep is too short to tell"
    # The counter ran through the sweep: ticks in every tenth of it.
    for i in range(10):
        lo, hi = start + (end - start) * i / 10, start + (end - start) * (i + 1) / 10
        assert any(lo <= t < hi for t in during), f"no tick in tenth {i}"


def test_ctrl_c_stops_a_sweep_between_walks_and_a_run_between_models():
    timer = threading.Timer(0.3, _thread.interrupt_main)
    start = time.perf_counter()
    timer.start()
    with pytest.raises(KeyboardInterrupt):
        pbi.sweep(ratios="0.5:1.5:2001", repetitions=3)  # minutes of work
    assert time.perf_counter() - start < 5.0
    timer = threading.Timer(0.3, _thread.interrupt_main)
    timer.start()
    with pytest.raises(KeyboardInterrupt):
        pbi.monte_carlo(STREAM, realisations=2000, models="pbi")
    # A run checks between its models: interrupted during PBI (the first, about a fifth of the
    # run), it stops before MO. Timed against PBI alone and the whole run on the same machine
    # just before, so that a loaded machine slows all alike: the interrupted run must have
    # skipped at least half of MO.
    start = time.perf_counter()
    pbi.simulate(STREAM, models="pbi")
    first = time.perf_counter() - start
    start = time.perf_counter()
    pbi.simulate(STREAM, models=("pbi", "mo"))
    whole = time.perf_counter() - start
    timer = threading.Timer(first / 3.0, _thread.interrupt_main)
    start = time.perf_counter()
    timer.start()
    with pytest.raises(KeyboardInterrupt):
        pbi.simulate(STREAM, models=("pbi", "mo"))
    interrupted = time.perf_counter() - start
    assert interrupted < first + 0.5 * (whole - first), (interrupted, first, whole)
    # And the next study runs as usual.
    assert len(pbi.sweep(ratios=[1.0], metronome=False, subjects=["SA"], models="pbi")) == 1


def test_identify_is_the_clis():
    record = ROOT / "fixtures/gait-imu/1-1-segment1.csv"
    strikes = ROOT / "fixtures/gait-imu/1-1-segment1-heel-strikes.csv"
    want = json.loads(cli("identify", str(record), "--mass", "70", "--heel-strikes", str(strikes), "--json").stdout)
    data = np.loadtxt(record, delimiter=",", skiprows=1)
    fits = pbi.identify(data[:, 1], 100.0, 70.0, np.loadtxt(strikes, skiprows=1))
    assert [f["rule"] for f in fits] == ["set", "add"]
    for got, fit in zip(fits, want["fits"]):
        for key in ["damping_n_s_per_m", "stiffness_n_per_m", "heel_strike_velocity_m_per_s", "nrmse_percent", "natural_frequency_hz", "damping_ratio"]:
            assert got[key] == fit[key], key
        assert got["std_damping_n_s_per_m"] == fit["std_dev"]["damping_n_s_per_m"]
        assert got["samples"] == fit["samples"] and got["degenerate"] == fit["degenerate"]


def test_compare_and_spectrogram_are_the_clis(tmp_path):
    cli("run", "--model", "mo", "--out", str(tmp_path))
    record = tmp_path / "mo.csv"
    want = json.loads(cli("compare", str(record), "--json").stdout)
    table = np.genfromtxt(record, delimiter=",", names=True)
    frame = pbi.compare(table["accel_m_s2"], 1024.0)
    assert frame["model"].tolist() == ["pbi", "mf", "mo"]
    for row, fit in zip(frame.to_dict("records"), want["models"]):
        for key, value in fit.items():
            assert row[key] == value, key
    assert frame.attrs["notes"] == want["notes"]
    # At another rate than the models' (resampled, and said so in the notes).
    low = table["accel_m_s2"][::2]
    path = tmp_path / "low.csv"
    path.write_text("time_s,accel_m_s2\n" + "".join(f"{i / 512.0!r},{v!r}\n" for i, v in enumerate(low.tolist())))
    want_low = json.loads(cli("compare", str(path), "--json").stdout)
    frame_low = pbi.compare(low, 512.0)
    assert frame_low.attrs["notes"] == want_low["notes"] and len(want_low["notes"]) == 2
    for row, fit in zip(frame_low.to_dict("records"), want_low["models"]):
        for key, value in fit.items():
            assert row[key] == value, key
    # MO against its own record: no lag, no error.
    mo = frame.set_index("model").loc["mo"]
    assert mo["lag_s"] == 0.0 and mo["nrmse_percent"] < 1e-9
    spectrum = json.loads(cli("spectrogram", str(record), "--band", "1.5:3", "--json").stdout)
    s = pbi.spectrogram(table["accel_m_s2"], 1024.0, band_hz=(1.5, 3.0))
    assert s["times_s"].tolist() == spectrum["times_s"]
    assert s["dominant_frequency_hz"].tolist() == spectrum["dominant_frequency_hz"]
    assert s["power"].shape == (len(s["times_s"]), len(s["frequencies_hz"]))
    assert s["fft_length"] == spectrum["fft_length"]


def test_check_is_the_clis():
    example = ROOT / "docs/examples/check/two-span.toml"
    want = json.loads(cli("check", str(example), "--models", "--json").stdout)
    got = pbi.check(example, models=True)
    # The same report; Python's pairs are tuples where JSON has lists.
    assert json.loads(json.dumps(got)) == want
    assert isinstance(got["interaction"][0]["peaks_m_s2"][0], tuple)
    # Keyword settings win over the scenario's [check] table, as flags do.
    tc5 = pbi.check(example, traffic_class="TC5")
    want = json.loads(cli("check", str(example), "--traffic-class", "TC5", "--json").stdout)
    assert json.loads(json.dumps(tc5)) == want
    assert tc5["report"]["checks"][0]["peak_accel_m_s2"] > got["report"]["checks"][0]["peak_accel_m_s2"]


def test_check_refuses_by_key():
    with pytest.raises(pbi.InputError) as e:
        pbi.check(guideline="hivoss", traffic_class="TC3")
    assert e.value.key == "width_m"
    with pytest.raises(pbi.InputError) as e:
        pbi.check(guideline="hivoss", width_m=2.0, traffic_class="TC9")
    assert e.value.key == "traffic_class"
    with pytest.raises(pbi.InputError) as e:
        pbi.check(guideline="uk-na", width_m=2.0, bridge_class="C", k1=-1.0)
    assert e.value.key == "k1"
    # The UK NA's edition as a year or a string; another year is refused by its key.
    for edition, title in [(2020, "NA+A1:2020"), ("2008", "(BSI 2008)")]:
        r = pbi.check(guideline="uk-na", width_m=2.0, bridge_class="C", edition=edition)
        assert title in r["report"]["title"]
    with pytest.raises(pbi.InputError) as e:
        pbi.check(guideline="uk-na", width_m=2.0, bridge_class="C", edition=2019)
    assert "edition" in str(e.value) and "2008 and 2020" in str(e.value)


def test_tmd_is_the_clis():
    want = json.loads(cli("tmd", "--mass-ratio", "0.03", "--iterations", "8", "--json").stdout)
    got = pbi.tmd(mass_ratio=0.03, iterations=8)
    assert json.loads(json.dumps(got)) == want
    paces = json.loads(cli("tmd", "--paces", "1.8:2.0:3", "--iterations", "4", "--json").stdout)
    assert json.loads(json.dumps(pbi.tmd(paces_hz=[1.8, 1.9, 2.0], iterations=4))) == paces
    # The request's keys are the keywords.
    with pytest.raises(pbi.InputError) as e:
        pbi.tmd(paces_hz=[])
    assert e.value.key == "paces_hz"
    with pytest.raises(pbi.InputError) as e:
        pbi.tmd(mode=99)
    assert e.value.key == "mode"


def test_export_writes_the_clis_files(tmp_path):
    cli("export", "--out", str(tmp_path / "cli"), "--modes", "3")
    names = pbi.Bridge.paper_beam().export(tmp_path / "py", modes=3)
    assert names == ["modal.toml", "shapes.csv", "matrices.toml", "M.mtx", "K.mtx", "line.csv"]
    assert files(tmp_path / "py") == files(tmp_path / "cli")
    with pytest.raises(pbi.InputError) as e:
        pbi.Bridge.paper_beam().export(tmp_path / "p2", modes=0)
    assert e.value.key == "modes"


def test_merge_is_the_clis(tmp_path):
    for k in (1, 2):
        pbi.sweep(**SWEEP, models="pbi", shard=(k, 2), out=tmp_path / f"s{k}")
    cli("merge", str(tmp_path / "s1"), str(tmp_path / "s2"), "--out", str(tmp_path / "cli"))
    assert pbi.merge([tmp_path / "s2", tmp_path / "s1"], tmp_path / "py") == "sweep"
    assert files(tmp_path / "py") == files(tmp_path / "cli")
    with pytest.raises(pbi.InputError) as e:
        pbi.merge([tmp_path / "s1", tmp_path / "s2"], tmp_path / "s1")
    assert e.value.key == "out"


def test_a_sweeps_refusals_name_the_keywords_and_the_file(tmp_path):
    with pytest.raises(pbi.InputError) as e:
        pbi.sweep(kick_cv=float("nan"))
    assert e.value.key == "kick_cv"
    with pytest.raises(pbi.InputError) as e:
        pbi.sweep(step_time_cv=-1.0)
    assert e.value.key == "step_time_cv"
    with pytest.raises(pbi.InputError) as e:
        pbi.sweep(ratios=[0.9, -1.0])
    assert e.value.key == "ratios[1]"
    with pytest.raises(pbi.InputError) as e:
        pbi.sweep(models=[])
    assert e.value.key == "models"
    with pytest.raises(pbi.InputError) as e:
        pbi.sweep(shard=(3, 2), out=tmp_path / "x")
    assert e.value.key == "shard"
    sweep_file = tmp_path / "bad.toml"
    sweep_file.write_text("repetitions = 0\n")
    with pytest.raises(pbi.InputError) as e:
        pbi.sweep(sweep_file)
    assert e.value.key == "repetitions" and e.value.file == str(sweep_file)
    with pytest.raises(pbi.InputError) as e:
        pbi.tmd(paces_hz=[float("nan")])
    assert e.value.key == "paces_hz[0]"
