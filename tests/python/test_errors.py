"""Every error a Python user can reach is a pbi.PbiError naming the key, the value and what is
allowed; none crashes the interpreter (a panic would surface as pyo3's PanicException, which
is not a PbiError, and fail these tests)."""

import math
import re

import numpy as np
import pytest

import pbi
from pbi.errors import FileError, InputError, InputTypeError, PbiError
from conftest import ROOT


def raises(kind, call, *args, **kwargs):
    with pytest.raises(kind) as caught:
        call(*args, **kwargs)
    assert isinstance(caught.value, PbiError)
    return caught.value


def test_a_wrong_value_in_a_dict_names_its_key_path():
    e = raises(InputError, pbi.Scenario.from_dict, {"walk": {"pace_frequency_hz": -1.0}})
    assert e.key == "walk.pace_frequency_hz"
    assert e.value == "-1"
    assert "> 0" in e.allowed or "positive" in e.allowed, e.allowed
    assert "walk.pace_frequency_hz" in str(e)
    e = raises(InputError, pbi.Scenario.from_dict, {"walkers": [{}, {"count": 0}]})
    assert e.key.startswith("walkers[1]"), e.key


def test_an_unknown_key_is_named_with_its_table():
    e = raises(InputError, pbi.Scenario.from_dict, {"walk": {"pace_hz": 2.0}})
    assert e.key == "walk.pace_hz"
    assert "pace_hz" in str(e) and "pace_frequency_hz" in str(e)
    e = raises(InputError, pbi.Scenario.from_dict, {"walkers": [{"presett": "SA"}]})
    assert e.key == "walkers[0].presett"


def test_a_wrong_type_in_a_dict_is_an_input_error():
    e = raises(InputError, pbi.Scenario.from_dict, {"walk": {"pace_frequency_hz": "fast"}})
    assert e.key == "walk.pace_frequency_hz"
    e = raises(InputError, pbi.Scenario.from_dict, {"walk": {"pace_frequency_hz": object()}})
    assert e.key == "walk.pace_frequency_hz"
    raises(InputError, pbi.Scenario.from_dict, {1: 2})
    raises(InputError, pbi.Scenario.from_dict, ["not", "a", "dict"])
    raises(InputError, pbi.Scenario.from_dict, {"walk": {"pace_frequency_hz": 10**30}})


def test_the_same_message_as_the_file(tmp_path):
    """A dict and a file with the same wrong key give the same key and allowed values."""
    file = tmp_path / "s.toml"
    file.write_text("[walk]\npace_frequency_hz = -1.0\n")
    a = raises(InputError, pbi.Scenario.from_file, file)
    b = raises(InputError, pbi.Scenario.from_dict, {"walk": {"pace_frequency_hz": -1.0}})
    assert (a.key, a.value, a.allowed) == (b.key, b.value, b.allowed)
    assert a.file == str(file) and b.file is None


def test_files_that_cannot_be_read(tmp_path):
    e = raises(FileError, pbi.Scenario.from_file, tmp_path / "missing.toml")
    assert e.file == str(tmp_path / "missing.toml")
    assert isinstance(e, OSError)
    bad = tmp_path / "bad.toml"
    bad.write_text("[walk\n")
    e = raises(FileError, pbi.Scenario.from_file, bad)
    assert "line 1" in str(e)
    raises(FileError, pbi.Bridge.from_file, tmp_path / "missing.toml")
    e = raises(InputError, pbi.Bridge.from_file, ROOT / "docs/examples/two-span/scenario.toml")
    assert "not a bridge file" in str(e)
    raises(InputError, pbi.Bridge.from_file, 42)


def test_wrong_arguments_of_the_functions():
    raises(InputError, pbi.simulate, models="pbi,xyz")
    e = raises(InputError, pbi.simulate, signal="lowpass:-3")
    assert e.key == "signal"
    raises(InputError, pbi.simulate, 3.14)
    raises(InputError, pbi.simulate, pbi.default_scenario(), walkers=[{}])
    raises(InputError, pbi.simulate, models=42)
    raises(InputError, pbi.sweep, threads=0, ratios="1:1:1")
    e = raises(InputError, pbi.sweep, ratios="0.7:x:3")
    assert e.key == "ratios"
    e = raises(InputError, pbi.sweep, ratios=[0.9, -1.0])
    assert e.key == "ratios[1]"
    raises(InputError, pbi.sweep, ratios="1:1:1", shard=(1, 2))
    raises(InputError, pbi.sweep, ratios="1:1:1", shard=(3, 2), out="x")
    raises(InputError, pbi.sweep, ratios="1:1:1", subjects=["SZ"])
    raises(InputError, pbi.sweep, ratios="1:1:1", repetitions=0)
    raises(InputTypeError, pbi.sweep, ratios="1:1:1", repetitions="many")
    raises(InputError, pbi.sweep, ratios="1:1:1", step_time_cv=-0.1)
    e = raises(InputError, pbi.sweep, ratios="0.5:1.5:1000", repetitions=10**5)
    assert "budget" in str(e)
    raises(InputError, pbi.monte_carlo, None, realisations=3)  # no stream in the default
    stream = ROOT / "docs/examples/crowd/stream.toml"
    raises(InputError, pbi.monte_carlo, stream, realisations=0)
    raises(InputError, pbi.merge, [], "out")
    raises(InputError, pbi.merge, [ROOT / "missing-shard"], "out")


def test_wrong_records():
    fs = 100.0
    t = np.arange(0, 10, 1 / fs)
    accel = np.sin(2 * np.pi * 2 * t)
    raises(InputError, pbi.identify, accel, fs, 70.0, [0.5, 1.0])
    # Three heel strikes are refused as the command line refuses them, keyed by the keyword.
    assert raises(InputError, pbi.identify, accel, fs, 70.0, [0.5, 1.0, 1.5]).key == "heel_strikes_s"
    assert raises(InputError, pbi.identify, accel, fs, 70.0, [0.5, 1.0, 1.5, 12.0]).key == "heel_strikes_s[3]"
    assert raises(InputError, pbi.identify, accel, fs, 70.0, [1.0, 1.001, 1.002, 1.003]).key == "heel_strikes_s[1]"
    raises(InputError, pbi.identify, accel, fs, -70.0, np.arange(0.5, 9, 0.5))
    raises(InputError, pbi.identify, accel, fs, 70.0, np.arange(0.5, 9, 0.5), rule="both ways")
    e = raises(InputError, pbi.identify, [1.0, math.nan, 2.0], fs, 70.0, [0.0, 0.01, 0.02])
    assert e.key == "accel_m_s2[1]"
    raises(InputError, pbi.identify, "abc", fs, 70.0, [0.1])
    raises(InputError, pbi.compare, accel[:10], fs)
    raises(InputError, pbi.compare, np.zeros(2000), fs)
    raises(InputError, pbi.compare, accel, fs, max_lag_s=100.0)
    raises(InputError, pbi.compare, accel, -fs)
    raises(InputError, pbi.spectrogram, accel, fs, band_hz=(3.0, 1.0))
    raises(InputError, pbi.spectrogram, accel, fs, band_hz=(1.0, 80.0))
    e = raises(InputError, pbi.spectrogram, accel, fs, window_s=100.0)
    assert e.key == "window_s"
    raises(InputError, pbi.spectrogram, accel, fs, overlap=1.0)
    raises(InputError, pbi.spectrogram, accel, fs, zero_pad=0)
    raises(InputError, pbi.spectrogram, accel, fs, zero_pad=10**9)
    raises(InputError, pbi.comfort_class, math.inf)
    raises(InputTypeError, pbi.comfort_class, "high")


def test_wrong_bridges():
    stations = np.linspace(0, 10, 11)
    shape = np.sin(np.pi * stations / 10)[:, None] / 100
    ok = pbi.Bridge.modal([2.0], [0.01], shape, stations)
    assert ok.length_m == 10.0
    e = raises(InputError, pbi.Bridge.modal, [2.0, 1.0], [0.01], np.hstack([shape, shape]), stations)
    assert e.key == "modal.frequencies_hz[1]"
    raises(InputError, pbi.Bridge.modal, [2.0], [0.01], shape[:5], stations)
    raises(InputError, pbi.Bridge.modal, [2.0], [1.5], shape, stations)
    raises(InputError, pbi.Bridge.modal, [2.0], [0.01], shape * 1e3, stations)
    raises(InputError, pbi.Bridge.modal, [2.0], [0.01], shape, stations[::-1])
    raises(InputError, pbi.Bridge.modal, [2.0], [0.01], np.zeros((2, 2, 2)), stations)
    raises(InputError, pbi.Bridge.modal, [math.nan], [0.01], shape, stations)
    raises(InputError, pbi.Bridge.modal, "2.0", [0.01], shape, stations)
    raises(InputError, pbi.Bridge.modal, [2.0], [0.01], shape, stations, interpolation="spline")
    e = raises(InputError, pbi.Bridge.from_dict, {"beam": {"spans_m": [10.0]}})
    assert "beam" in (e.key or str(e))
    with pytest.raises(InputError):
        ok.modes(5)


def test_the_hierarchy():
    assert issubclass(InputError, ValueError) and issubclass(InputTypeError, TypeError)
    for name in ["InputError", "FileError", "ModelError", "ShardError", "OutputError"]:
        assert issubclass(getattr(pbi, name), PbiError)


@pytest.mark.parametrize(
    "call, kwargs, kind, key",
    [
        (pbi.sweep, dict(ratios="1:1:1", repetitions=-1), InputError, "repetitions"),
        (pbi.sweep, dict(ratios="1:1:1", threads=-2), InputError, "threads"),
        (pbi.sweep, dict(ratios="1:1:1", seed=-1), InputError, "seed"),
        (pbi.sweep, dict(ratios="1:1:1", repetitions=2**70), InputError, "repetitions"),
        (pbi.sweep, dict(ratios="1:1:1", repetitions=2.5), InputTypeError, "repetitions"),
        (pbi.sweep, dict(ratios="1:1:1", threads=True), InputTypeError, "threads"),
        (pbi.sweep, dict(ratios="1:1:1", repetitions="many"), InputTypeError, "repetitions"),
        (pbi.monte_carlo, dict(realisations=-5), InputError, "realisations"),
        (pbi.monte_carlo, dict(realisations=3, seed=-7), InputError, "seed"),
        (pbi.Bridge.paper_beam().modes, dict(n=-1), InputError, "n"),
        (pbi.Bridge.paper_beam().mode_shapes, dict(positions_m=[1.0], n=-1), InputError, "n"),
        (pbi.lateral_coefficients, dict(cycles=-1), InputError, "cycles"),
        (pbi.lateral_coefficients, dict(cycles=1.5), InputTypeError, "cycles"),
        (
            pbi.lateral_stability,
            dict(bridge=ROOT / "docs/examples/lateral/stockton.toml", modes=-1),
            InputError,
            "modes",
        ),
    ],
)
def test_a_whole_number_argument_out_of_range_or_of_another_type_is_keyed(call, kwargs, kind, key):
    # Where pyo3's own conversion raised a bare OverflowError (issue 36), a keyed PbiError.
    e = raises(kind, call, **kwargs)
    assert e.key == key, str(e)
    assert "whole number" in e.allowed, str(e)


def test_a_numpy_integer_is_a_whole_number():
    kwargs = dict(ratios="1:1:1", subjects=["SA"], models="mf")
    numpy = pbi.sweep(**kwargs, repetitions=np.int64(2), threads=np.int32(1))
    plain = pbi.sweep(**kwargs, repetitions=2, threads=1)
    assert numpy.equals(plain) and len(plain) > 0


def test_a_missing_file_is_a_file_not_found_error(tmp_path):
    """What Python code expects of a missing file: FileNotFoundError, filename and errno."""
    import errno

    from pbi.errors import MissingFileError

    missing = tmp_path / "missing.toml"
    for read in (pbi.Scenario.from_file, pbi.Bridge.from_file):
        e = raises(MissingFileError, read, missing)
        assert isinstance(e, FileNotFoundError) and isinstance(e, FileError)
        assert e.filename == str(missing) == e.file
        assert e.errno == errno.ENOENT
    with pytest.raises(FileNotFoundError):
        pbi.Scenario.from_file(missing)
    bad = tmp_path / "bad.toml"
    bad.write_text("[walk\n")
    e = raises(FileError, pbi.Scenario.from_file, bad)
    assert e.filename == str(bad) and not isinstance(e, FileNotFoundError)


def test_a_walker_preset_is_checked_where_it_is_written():
    e = raises(InputError, pbi.Walker, "SZ")
    assert e.key == "pedestrian" and "SZ" in str(e)
    raises(InputTypeError, pbi.Walker, 3)
    assert pbi.Walker("SB").to_dict() == {"preset": "SB"}
    assert pbi.Walker(pbi.SC).to_dict()["mass_kg"] == pbi.SC.mass_kg


def test_subjects_as_one_name_or_a_list():
    """`subjects="SA"` is the subject SA (as `models="pbi"` is one model), never S and A."""
    one = pbi.sweep(subjects="SA", ratios="0.9:1.0:2", models="mf", metronome=False)
    assert set(one["subject"]) == {"SA"}
    two = pbi.sweep(subjects="SA,SB", ratios="0.9:1.0:2", models="mf", metronome=False)
    assert set(two["subject"]) == {"SA", "SB"}
    listed = pbi.sweep(subjects=["SA", "SB"], ratios="0.9:1.0:2", models="mf", metronome=False)
    assert list(listed["peak_accel_m_s2"]) == list(two["peak_accel_m_s2"])
    e = raises(InputTypeError, pbi.sweep, subjects=3, ratios="0.9:1.0:2")
    assert e.key == "subjects"
    e = raises(InputError, pbi.sweep, subjects="SZ", ratios="0.9:1.0:2")
    assert "SZ" in str(e)


def test_comfort_classes_as_the_sweep_names_them():
    rows = pbi.sweep(ratios="0.7:1.1:9", models="pbi", metronome=False)
    named = pbi.comfort_class(rows["peak_accel_m_s2"])
    assert list(named) == list(rows["comfort_class"])
    assert pbi.comfort_class(0.2) == "maximum" and pbi.comfort_class(3.0) == "unacceptable"
    grid = pbi.comfort_class(np.array([[0.1, 0.7], [1.5, 2.6]]))
    assert grid.shape == (2, 2) and grid[1, 0] == "minimum"
    assert [c[0] for c in pbi.COMFORT_CLASSES] == ["maximum", "mean", "minimum", "unacceptable"]
    e = raises(InputError, pbi.comfort_class, [0.1, math.nan])
    assert e.key == "peak_accel_m_s2[1]"
    raises(InputTypeError, pbi.comfort_class, True)
    raises(InputTypeError, pbi.comfort_class, ["high"])


def test_a_conversion_of_an_argument_names_it():
    """Where pyo3's own conversion gave a message naming no argument (issue 36)."""
    fs = 100.0
    accel = np.sin(2 * np.pi * 2 * np.arange(0, 10, 1 / fs))
    strikes = np.arange(0.5, 9, 0.5)
    e = raises(InputTypeError, pbi.identify, accel, "100", 70.0, strikes)
    assert e.key == "sample_rate_hz" and e.value == "'100'" and "number" in e.allowed, str(e)
    e = raises(InputTypeError, pbi.identify, accel, fs, "heavy", strikes)
    assert e.key == "mass_kg"
    e = raises(InputTypeError, pbi.spectrogram, accel, fs, band_hz=3.0)
    assert e.key == "band_hz" and e.value == "3.0" and "two numbers" in e.allowed, str(e)
    assert "band_hz" in str(e) and "3.0" in str(e)
    e = raises(InputTypeError, pbi.compare, accel, fs, max_lag_s="long")
    assert e.key == "max_lag_s"
    e = raises(InputTypeError, pbi.sweep, ratios="1:1:1", metronome="yes")
    assert e.key == "metronome" and e.value == "'yes'"
    e = raises(InputTypeError, pbi.identify, accel, fs, 70.0, strikes, rule=2)
    assert e.key == "rule"


@pytest.mark.parametrize(
    "call, kwargs, kind, key",
    [
        (pbi.tmd, dict(mode=-1), InputError, "mode"),
        (pbi.tmd, dict(iterations=-3), InputError, "iterations"),
        (pbi.tmd, dict(mode=1.5), InputTypeError, "mode"),
        (pbi.spectrogram, dict(signal=[0.0] * 1000, sample_rate_hz=100.0, zero_pad=-1), InputError, "zero_pad"),
        (pbi.spectrogram, dict(signal=[0.0] * 1000, sample_rate_hz=100.0, zero_pad=2.0), InputTypeError, "zero_pad"),
        (pbi.sweep, dict(ratios="1:1:1", shard=(-1, 2), out="x"), InputError, "shard"),
        (pbi.sweep, dict(ratios="1:1:1", shard=3, out="x"), InputTypeError, "shard"),
    ],
)
def test_whole_numbers_with_a_default_are_keyed(call, kwargs, kind, key):
    e = raises(kind, call, **kwargs)
    assert e.key == key, str(e)


def test_a_modal_bridge_from_arrays_blames_the_argument():
    stations = np.linspace(0, 10, 11)
    shape = np.sin(np.pi * stations / 10)[:, None] / 100
    bad = shape.copy()
    bad[4, 0] = math.nan
    e = raises(InputError, pbi.Bridge.modal, [2.0], [0.01], bad, stations)
    assert e.key == "shapes[4][0]" and e.file is None and e.line is None, str(e)
    assert "finite" in e.allowed and "unit" not in str(e)
    unsorted = stations.copy()
    unsorted[[3, 4]] = unsorted[[4, 3]]
    e = raises(InputError, pbi.Bridge.modal, [2.0], [0.01], shape, unsorted)
    assert e.key == "stations_m[4]" and e.value == "3" and "increase" in e.allowed, str(e)
    assert e.file is None and not re.search(r"line \d", str(e)) and "shift" not in str(e)
    # A row of the wrong length is the row of `shapes`, not a line of a file.
    rows = [[0.01]] * 5 + [[0.01, 0.02]] + [[0.01]] * 5
    e = raises(InputError, pbi.Bridge.modal, [2.0], [0.01], rows, stations)
    assert e.key == "shapes[5]" and e.file is None and not re.search(r"line \d", str(e)), str(e)


def test_a_missing_field_is_keyed_by_the_field():
    beam = {"spans_m": [10.0], "supports": [{"kind": "pin"}, {"kind": "roller"}], "mass_per_length_kg_per_m": 500.0}
    e = raises(InputError, pbi.Bridge.from_dict, {"beam": beam})
    assert e.key == "beam.flexural_rigidity_n_m2", e.key
    e = raises(InputError, pbi.Scenario.from_dict, {"streams": [{"duration_s": 10.0}]})
    assert e.key == "streams[0].arrivals", e.key
