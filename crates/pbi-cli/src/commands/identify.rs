//! `pbi identify`: c_p, k_p and ẇ(t₀) of a walker from rigid-floor body accelerations.

use anyhow::{Result, anyhow, bail};
use pbi_cli::plot::Series;
use serde::Serialize;
use std::path::PathBuf;

/// Which heel-strike rules to fit.
#[derive(clap::ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum RuleArg {
    /// ẇ is set to ẇ(t₀) at each heel strike.
    Set,
    /// ẇ(t₀) is added to ẇ at each heel strike.
    Add,
    /// Both, and name the better fit.
    Both,
}

/// Identify a walker's c_p, k_p and ẇ(t₀) from rigid-floor body accelerations: a CSV
/// `time_s,accel_m_s2` (vertical, gravity removed) or an IMU trial `N-M.json` (beside its
/// `N-M_lb.txt`).
#[derive(clap::Args, Debug)]
pub struct Args {
    /// The record.
    record: PathBuf,
    /// Body mass \[kg\] (an IMU trial's own weight when omitted).
    #[arg(long)]
    mass: Option<f64>,
    /// Heel strikes, a CSV with one column `time_s`.
    #[arg(long, conflicts_with = "detect")]
    heel_strikes: Option<PathBuf>,
    /// Detect the heel strikes from the signal.
    #[arg(long)]
    detect: bool,
    /// Heel-strike rule of the model: set, add, or both (then the better one is named).
    #[arg(long, value_enum, default_value_t = RuleArg::Both)]
    rule: RuleArg,
    /// Print JSON.
    #[arg(long)]
    json: bool,
    /// Plot the measured and fitted acceleration (first segment) to this .svg or .png file,
    /// or to `DIR/identify.svg` and `DIR/identify.png`.
    #[arg(long)]
    plot: Option<PathBuf>,
}

pub fn run(args: Args) -> Result<()> {
    let Args {
        record,
        mass,
        heel_strikes,
        detect,
        rule,
        json,
        plot,
    } = args;
    let record = record.as_path();
    use biodyn::HeelStrikeRule;
    use biodyn::identify::{FitOptions, Segment, fit};
    let rules: Vec<HeelStrikeRule> = match rule {
        RuleArg::Set => vec![HeelStrikeRule::Set],
        RuleArg::Add => vec![HeelStrikeRule::Add],
        RuleArg::Both => vec![HeelStrikeRule::Set, HeelStrikeRule::Add],
    };
    if let Some(m) = mass
        && !(m.is_finite() && m > 0.0)
    {
        bail!("`--mass` = {m}: the body mass must be a finite number > 0 kg");
    }
    let is_imu = record.extension().and_then(|e| e.to_str()) == Some("json");
    let (segments, fs, mass_kg, label) = if is_imu {
        if heel_strikes.is_some() {
            bail!("`--heel-strikes`: an IMU trial carries its own heel strikes (or use --detect)");
        }
        let trial = pbi_study::imu::read_trial(record)?;
        let mut segments = trial.segments.clone();
        if detect {
            for seg in &mut segments {
                seg.heel_strikes_s =
                    pbi_study::imu::detect_heel_strikes(&seg.accel_m_s2, trial.sample_rate_hz, 0.3);
            }
        }
        let m = mass.unwrap_or(trial.meta.weight);
        (
            segments,
            trial.sample_rate_hz,
            m,
            format!("subject {}, trial {}", trial.meta.subject, trial.meta.trial),
        )
    } else {
        let rec = pbi_study::measured::read_record(record, "accel_m_s2", 16)?;
        let Some(m) = mass else {
            bail!("`--mass` is needed for a CSV record (the body mass in kg)")
        };
        let strikes: Vec<f64> = match (&heel_strikes, detect) {
            (Some(file), _) => {
                let strikes = pbi_study::measured::read_heel_strikes(file)?;
                let end_s = rec.start_s + (rec.values.len() - 1) as f64 / rec.sample_rate_hz;
                if let Some((k, t)) = strikes
                    .iter()
                    .enumerate()
                    .find(|(_, t)| !(rec.start_s..=end_s).contains(*t))
                {
                    bail!(
                        "`{}`: heel strike {} at {t} s lies outside the record `{}` ({} to {end_s} \
                         s); a heel-strike file gives the times of its own record",
                        file.display(),
                        k + 1,
                        record.display(),
                        rec.start_s
                    );
                }
                if strikes.len() < 4 {
                    bail!(
                        "`{}`: {} heel strikes; a fit needs at least 4 (two steps after settling)",
                        file.display(),
                        strikes.len()
                    );
                }
                strikes.into_iter().map(|t| t - rec.start_s).collect()
            }
            (None, true) => {
                pbi_study::imu::detect_heel_strikes(&rec.values, rec.sample_rate_hz, 0.3)
            }
            (None, false) => bail!("give `--heel-strikes FILE` or `--detect`"),
        };
        let strikes: Vec<f64> = strikes.into_iter().filter(|t| *t >= 0.0).collect();
        if strikes.is_empty() {
            bail!(
                "`{}`: no heel strike found inside the record",
                record.display()
            );
        }
        let s0 = (strikes[0] * rec.sample_rate_hz).round() as usize;
        let seg = Segment {
            accel_m_s2: rec.values[s0..].to_vec(),
            heel_strikes_s: strikes.iter().map(|t| t - strikes[0]).collect(),
        };
        (
            vec![seg],
            rec.sample_rate_hz,
            m,
            record.display().to_string(),
        )
    };
    let samples: usize = segments.iter().map(|s| s.accel_m_s2.len()).sum();
    pbi_param::limits::FIT_SAMPLES.check(
        record.display().to_string(),
        format!("a record of {samples} samples"),
        samples as f64,
        "cut the record to a stretch of steady walking (a minute or two) and identify from that",
    )?;
    let mut fits = Vec::new();
    for r in &rules {
        let f = fit(
            mass_kg,
            &segments,
            FitOptions {
                sample_rate_hz: fs,
                rule: *r,
                settle_steps: 2,
            },
        )
        .map_err(|e| anyhow!("`{}`: {e}", record.display()))?;
        fits.push((*r, f));
    }
    // The better rule: the lower NRMSE among the fits that identify something.
    let best = fits
        .iter()
        .filter(|(_, f)| !f.is_degenerate())
        .min_by(|a, b| a.1.nrmse_percent.total_cmp(&b.1.nrmse_percent))
        .or_else(|| fits.first())
        .expect("at least one rule");
    for (r, f) in &fits {
        if f.is_degenerate() {
            eprintln!(
                "warning: the {} rule's fit is degenerate (c_p = {:.3} N·s/m, ζ = {:.1e}, standard \
                 deviations {}): this record does not determine the walker's parameters; try \
                 other heel strikes (--heel-strikes FILE) or a longer record",
                r.name(),
                f.pedestrian.damping_n_s_per_m,
                f.damping_ratio,
                if f.std_dev.iter().all(|s| s.is_finite()) {
                    "finite"
                } else {
                    "undefined"
                }
            );
        }
    }
    for file in super::plot_files(plot.as_deref(), "identify")? {
        let (r, f) = best;
        let seg = &segments[0];
        let end = (seg.accel_m_s2.len() - 1) as f64 / fs;
        let model = biodyn::rigid_floor_at(&f.pedestrian, &seg.heel_strikes_s, end, *r, fs)?;
        let series = [
            Series {
                label: "measured".into(),
                values: &seg.accel_m_s2,
                sample_rate_hz: fs,
                start_s: 0.0,
            },
            Series {
                label: format!("fitted ({} rule)", r.name()),
                values: &model.body_accel_m_s2,
                sample_rate_hz: fs,
                start_s: 0.0,
            },
        ];
        pbi_cli::plot::time_history(
            &file,
            &format!("BCOM vertical acceleration, {label}"),
            "acceleration [m/s²]",
            &series,
            &pbi_cli::plot::Marks {
                times_s: &seg.heel_strikes_s,
                times_label: "heel strikes",
                limits: &[],
            },
        )?;
    }
    let rows: Vec<FitReport> = fits
        .iter()
        .map(|(r, f)| FitReport {
            rule: r.name(),
            mass_kg: f.pedestrian.mass_kg,
            damping_n_s_per_m: f.pedestrian.damping_n_s_per_m,
            stiffness_n_per_m: f.pedestrian.stiffness_n_per_m,
            heel_strike_velocity_m_per_s: f.pedestrian.heel_strike_velocity_m_per_s,
            std_dev: StdDev {
                damping_n_s_per_m: f.std_dev[0],
                stiffness_n_per_m: f.std_dev[1],
                heel_strike_velocity_m_per_s: f.std_dev[2],
            },
            natural_frequency_hz: f.natural_frequency_hz,
            damping_ratio: f.damping_ratio,
            nrmse_percent: f.nrmse_percent,
            samples: f.samples,
            degenerate: f.is_degenerate(),
        })
        .collect();
    let steps: usize = segments.iter().map(|s| s.heel_strikes_s.len()).sum();
    if json {
        let out = Report {
            record: record.display().to_string(),
            label: &label,
            sample_rate_hz: fs,
            segments: segments.len(),
            heel_strikes: steps,
            fits: rows,
            better_rule: best.0.name(),
        };
        println!("{}", serde_json::to_string_pretty(&out)?);
        return Ok(());
    }
    println!(
        "{label}: {} segment(s), {steps} heel strikes, {fs} Hz, m = {mass_kg} kg",
        segments.len()
    );
    for (r, f) in &fits {
        let p = f.pedestrian;
        println!(
            "{:>4} rule: c = {:.1} ± {:.1} N·s/m, k = {:.0} ± {:.0} N/m, ẇ(t₀) = {:.3} ± {:.3} m/s; f_n = {:.3} Hz, ζ = {:.3}; NRMSE {:.2} %",
            r.name(),
            p.damping_n_s_per_m,
            f.std_dev[0],
            p.stiffness_n_per_m,
            f.std_dev[1],
            p.heel_strike_velocity_m_per_s,
            f.std_dev[2],
            f.natural_frequency_hz,
            f.damping_ratio,
            f.nrmse_percent
        );
    }
    if fits.len() > 1 {
        match fits.iter().filter(|(_, f)| !f.is_degenerate()).count() {
            0 => println!("neither rule identifies this walker"),
            _ => println!("the {} rule fits better", best.0.name()),
        }
    }
    Ok(())
}

/// What `pbi identify --json` prints.
#[derive(Serialize)]
struct Report<'a> {
    /// The record.
    record: String,
    /// Its label (subject and trial, or the file's name).
    label: &'a str,
    /// Its sample rate \[Hz\].
    sample_rate_hz: f64,
    /// Walking segments fitted.
    segments: usize,
    /// Heel strikes in them.
    heel_strikes: usize,
    /// One fit per heel-strike rule.
    fits: Vec<FitReport>,
    /// The rule with the lower NRMSE.
    better_rule: &'static str,
}

/// The pedestrian fitted with one heel-strike rule.
#[derive(Serialize)]
struct FitReport {
    rule: &'static str,
    mass_kg: f64,
    damping_n_s_per_m: f64,
    stiffness_n_per_m: f64,
    heel_strike_velocity_m_per_s: f64,
    std_dev: StdDev,
    natural_frequency_hz: f64,
    damping_ratio: f64,
    nrmse_percent: f64,
    samples: usize,
    /// The record does not determine the parameters ([`biodyn::identify::Fit::is_degenerate`]).
    degenerate: bool,
}

/// Standard deviations of the fitted parameters (from the Jacobian at the optimum).
#[derive(Serialize)]
struct StdDev {
    damping_n_s_per_m: f64,
    stiffness_n_per_m: f64,
    heel_strike_velocity_m_per_s: f64,
}
