//! The study library used as a program would, without the CLI.

use pbi_study::{MODELS, Model, RunSummary, ScenarioFile, parse_models};

#[test]
fn model_lists_expand_all_and_name_the_key_of_an_unknown_model() {
    assert_eq!(
        parse_models(&["pbi", "all"], "models").unwrap(),
        [Model::Pbi, Model::Mf, Model::Mo]
    );
    assert_eq!(
        parse_models(&["mo", "mf"], "models").unwrap(),
        [Model::Mo, Model::Mf]
    );
    let e = parse_models(&["pbi", "xx"], "models").unwrap_err();
    assert_eq!(e.key, pbi_param::KeyPath::from("models"));
    assert_eq!(e.value, "\"xx\"");
    assert!(e.allowed.contains("pbi, mf, mo"), "{e}");
    for m in MODELS {
        assert_eq!(Model::named(m.name()), Some(m));
    }
}

/// A library error reaches the caller with the key as written in the file: the table path
/// in front of the key the library knows (a group's `count`, a walk's pace).
#[test]
fn scenario_errors_carry_the_key_path_of_the_file() {
    let bad_group: ScenarioFile =
        toml::from_str("[[walkers]]\npreset = \"SA\"\n[[walkers]]\npreset = \"SB\"\ncount = 0\n")
            .unwrap();
    let e = bad_group.build(None).unwrap_err().to_string();
    assert!(e.contains("`walkers[1].count` = 0"), "{e}");
    let bad_pace: ScenarioFile = toml::from_str("[walk]\npace_frequency_hz = -2.0\n").unwrap();
    let e = bad_pace.build(None).unwrap_err().to_string();
    assert!(e.contains("`walk.pace_frequency_hz` = -2"), "{e}");
    let bad_harmonic: ScenarioFile = toml::from_str(
        "[mf]\ncustom_harmonics = [{ order = 1, amplitude = 0.4, phase_rad = 0.0 }, { order = 0, amplitude = 0.1, phase_rad = 0.0 }]\n",
    )
    .unwrap();
    let e = bad_harmonic.build(None).unwrap_err().to_string();
    assert!(e.contains("`mf.custom_harmonics[1]`"), "{e}");
}

/// The three models of the default scenario through the library: one summary each, on the
/// same grid, the PBI peak as pinned by the CLI's golden file (fixtures/golden).
#[test]
fn the_default_scenario_runs_every_model() {
    let scenario = ScenarioFile::default().build(None).unwrap();
    let walkers = scenario.run_walkers().unwrap();
    let summaries: Vec<RunSummary> = MODELS
        .into_iter()
        .map(|m| RunSummary::of(m, &scenario.simulate(m, &walkers).unwrap()))
        .collect();
    assert_eq!(summaries[0].model, "pbi");
    assert_eq!(summaries[0].samples, 21_019);
    let golden: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(
            std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
                .join("../../fixtures/golden/default-run.json"),
        )
        .unwrap(),
    )
    .unwrap();
    let pinned = golden["models"][0]["peak_accel_m_s2"].as_f64().unwrap();
    assert!((summaries[0].peak_accel_m_s2 - pinned).abs() <= 1e-7 * pinned);
    for s in &summaries[1..] {
        assert!(s.peak_accel_m_s2 > 0.1 && s.peak_accel_m_s2 < 5.0, "{s:?}");
    }
}
