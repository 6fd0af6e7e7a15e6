//! The dense-crowd example of docs/crowds.md: a scenario's stream (realisation 0) run once in
//! PBI, timed against the time it simulates, and the first mode's frequency drop and added
//! damping read two ways: from the bridge modes with the crowd standing where it is when the
//! deck holds the most walkers (`pbi_core::frozen::crowd_modes`), and from the walking crowd's
//! response while the deck is full: output only (random decrement of the deck's acceleration,
//! `pbi_metrics::decay`), and as a hammer test would (impulses on the deck, their free decays
//! with the crowd walking, fitted, against the standing crowd at the same instants).
//!
//! ```sh
//! cargo run --release -p pbi-study --example dense_crowd -- docs/examples/crowd/dense-tc3.toml
//! # arrivals for 600 s instead of the scenario's 60 s (a longer record to read the response)
//! cargo run --release -p pbi-study --example dense_crowd -- docs/examples/crowd/dense-tc3.toml 600
//! ```

use pbi_core::frozen::crowd_modes;
use pbi_core::{Impulse, Solver};
use pbi_metrics::decay::{fit_decay, random_decrement};
use pbi_metrics::filter::{Band, Sos};
use pbi_study::{Model, load_scenario};
use std::path::PathBuf;
use std::process::ExitCode;

fn main() -> ExitCode {
    let Some(path) = std::env::args_os().nth(1).map(PathBuf::from) else {
        eprintln!("usage: dense_crowd SCENARIO.toml [ARRIVALS_S]");
        return ExitCode::from(2);
    };
    let arrivals_s = match std::env::args().nth(2).map(|a| a.parse::<f64>()) {
        None => None,
        Some(Ok(d)) if d.is_finite() && d > 0.0 => Some(d),
        Some(_) => {
            eprintln!("error: ARRIVALS_S must be a number of seconds > 0");
            return ExitCode::from(2);
        }
    };
    match run(&path, arrivals_s) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::FAILURE
        }
    }
}

fn run(path: &std::path::Path, arrivals_s: Option<f64>) -> Result<(), Box<dyn std::error::Error>> {
    let mut scenario = load_scenario(Some(path))?;
    if let Some(d) = arrivals_s {
        scenario.streams.iter_mut().for_each(|s| s.duration_s = d);
    }
    let walkers = scenario.run_walkers()?;
    let end = walkers.iter().map(|w| w.exit_time_s).fold(0.0, f64::max);
    // The instant with the most walkers on the deck (every 0.25 s).
    let on_deck = |t: f64| {
        walkers
            .iter()
            .enumerate()
            .filter_map(|(i, w)| {
                let last = w.footfalls.iter().rev().find(|f| f.time_s <= t)?;
                (t < w.exit_time_s).then_some((i, last.position_m))
            })
            .collect::<Vec<_>>()
    };
    let (t, contacts) = (0..(end / 0.25) as usize)
        .map(|i| i as f64 * 0.25)
        .map(|t| (t, on_deck(t)))
        .max_by_key(|(_, c)| c.len())
        .ok_or("no walker on the deck")?;
    let mass: f64 = contacts
        .iter()
        .map(|&(i, _)| walkers[i].pedestrian.mass_kg)
        .sum();
    println!("{}", scenario.name);
    println!(
        "{} walkers in the realisation, {} on the deck at t = {t:.2} s ({mass:.0} kg)",
        walkers.len(),
        contacts.len(),
    );
    let solver = Solver::new(&scenario.bridge, scenario.options.clone())?;
    println!(
        "standing crowd: mode, bare f [Hz] and ζ [%], with the crowd f and ζ, drop [%], share"
    );
    let standing = crowd_modes(&solver, &walkers, &contacts)?;
    for m in &standing {
        println!(
            "  {}  {:7.4} {:6.3}   {:7.4} {:6.3}   {:6.2}   {:.3}",
            m.mode,
            m.bare.natural_frequency_hz,
            100.0 * m.bare.damping_ratio,
            m.coupled.natural_frequency_hz,
            100.0 * m.coupled.damping_ratio,
            100.0 * (1.0 - m.coupled.natural_frequency_hz / m.bare.natural_frequency_hz),
            m.share,
        );
    }
    // Timed twice: with every channel (the deck's and each walker's, as `pbi run` records
    // them) and with the deck's response only (as a Monte Carlo realisation records it).
    // (Not when the arrivals are lengthened for the readings below, which run it themselves.)
    let runs: &[bool] = if arrivals_s.is_some() {
        &[]
    } else {
        &[true, false]
    };
    for &every_channel in runs {
        let clock = std::time::Instant::now();
        let response = if every_channel {
            scenario.simulate(Model::Pbi, &walkers)?
        } else {
            let mut options = scenario.options.clone();
            options.output.channels = Some(vec![pbi_core::Channel::ResponseAccel]);
            Solver::new(&scenario.bridge, options)?.run(&walkers)?
        };
        let elapsed = clock.elapsed().as_secs_f64();
        let simulated = response.samples as f64 / response.sample_rate_hz;
        let stats = &response.stats;
        let engine = match stats.series_steps {
            0 => format!(
                "exact engine: {} configurations, {} carried over a footfall, {} decomposed afresh",
                stats.configurations,
                stats.updated_decompositions,
                stats.configurations - stats.updated_decompositions - stats.secular_decompositions,
            ),
            steps => format!("structured integrator: {steps} series steps"),
        };
        println!(
            "PBI run ({}): {simulated:.1} s simulated in {elapsed:.2} s on {} threads ({:.1}× \
             real time); {engine}; peak {:.3} m/s² (raw)",
            if every_channel {
                "every channel"
            } else {
                "the response only"
            },
            rayon::current_num_threads(),
            simulated / elapsed,
            response.data[0].iter().fold(0.0f64, |m, v| m.max(v.abs())),
        );
    }
    // The walking crowd's first mode, from the response while the deck is full: from one
    // median crossing after the first arrival to the last arrival.
    let mut crossing: Vec<f64> = walkers
        .iter()
        .map(|w| w.exit_time_s - w.entry_time_s())
        .collect();
    crossing.sort_by(f64::total_cmp);
    let entries = walkers.iter().map(|w| w.entry_time_s());
    let first = entries.clone().fold(f64::INFINITY, f64::min);
    let last = entries.fold(f64::NEG_INFINITY, f64::max);
    let (from, to) = (first + crossing[crossing.len() / 2], last);
    if to - from < 100.0 {
        println!(
            "the deck is full for {:.0} s only: lengthen the arrivals (a second argument, e.g. \
             600) to read the walking crowd's mode from its response",
            (to - from).max(0.0)
        );
        return Ok(());
    }
    let mut options = scenario.options.clone();
    options.output.channels = Some(vec![pbi_core::Channel::ResponseAccel]);
    let mut solver = Solver::new(&scenario.bridge, options)?;
    let clock = std::time::Instant::now();
    let response = solver.run(&walkers)?;
    let first_run_s = clock.elapsed().as_secs_f64();
    let fs = response.sample_rate_hz;
    println!(
        "PBI run (the response only): {:.1} s simulated in {first_run_s:.1} s",
        response.samples as f64 / fs
    );
    let mode = standing.first().ok_or("no bridge mode")?;
    let (f_bare, f1) = (
        mode.bare.natural_frequency_hz,
        mode.coupled.natural_frequency_hz,
    );
    let band = Sos::butterworth(4, Band::BandPass(0.8 * f1, 1.2 * f1), fs)?;
    let drop = |f: f64| 100.0 * (1.0 - f / f_bare);

    // 1. Output only: the random decrement signature of the response, fitted from its start
    //    and from 1–4 s on. The walkers' forcing is not broadband but near-periodic (each walker
    //    a line at its own pace, the paces gathered about 1.87 Hz), so the signature is not the
    //    mode's decay alone, and the readings do not settle.
    let span = (from * fs) as usize..((to * fs) as usize).min(response.samples);
    let filtered = band.filter_zero_phase(&response.data[0][span]);
    let (signature, _) = random_decrement(&filtered, (20.0 * fs) as usize, None)?;
    let readings: Vec<String> = [0.0, 1.0, 2.0, 3.0, 4.0]
        .iter()
        .map(|&skip_s| {
            let d = fit_decay(&signature[(skip_s * fs) as usize..], fs, 0.2, 400)?;
            Ok(format!(
                "from {skip_s} s: f {:.4} Hz, ζ {:.2} %",
                d.natural_frequency_hz,
                100.0 * d.damping_ratio
            ))
        })
        .collect::<Result<_, Box<dyn std::error::Error>>>()?;
    println!(
        "walking crowd, output only (random decrement over {from:.0}–{to:.0} s, band \
         {:.3}–{:.3} Hz): {}",
        0.8 * f1,
        1.2 * f1,
        readings.join("; ")
    );

    // 2. Input and output, as a hammer test on a walked-on deck: impulses of 100 N·s at
    //    mid-span every 20 s through the window; the same run without them subtracted (with the
    //    heel-strike rule `set` or `add` the run is linear in the impulses), leaving each impulse's free
    //    decay with the crowd walking. Each is band-passed and fitted from 1 s after the blow
    //    (past the filter's own ringing) for 15 s, against the standing crowd at that instant.
    let blows: Vec<Impulse> = (0..)
        .map(|i| from + 20.0 * i as f64)
        .take_while(|&t| t + 20.0 <= to)
        .map(|t| Impulse {
            time_s: t,
            position_m: 0.5 * scenario.bridge.line.deck_length_m(),
            impulse_n_s: 100.0,
        })
        .collect();
    let clock = std::time::Instant::now();
    let with = solver.run_with_impulses(&walkers, &blows)?;
    let difference: Vec<f64> = with.data[0]
        .iter()
        .zip(&response.data[0])
        .map(|(a, b)| a - b)
        .collect();
    let decays = band.filter_zero_phase(&difference);
    println!(
        "{} impulses over {from:.0}–{to:.0} s (the runs without and with them: {first_run_s:.1} \
         s and {:.1} s); each blow's decay walking, then the crowd standing where it is at the \
         blow:",
        blows.len(),
        clock.elapsed().as_secs_f64()
    );
    let mut rows = Vec::new();
    for blow in &blows {
        let start = ((blow.time_s + 1.0) * fs) as usize;
        let decay = fit_decay(&decays[start..start + (15.0 * fs) as usize], fs, 0.2, 400)?;
        let contacts = on_deck(blow.time_s);
        let still = crowd_modes(&solver, &walkers, &contacts)?[0].coupled;
        println!(
            "  t {:6.1} s, {:3} on the deck: walking f {:.4} Hz, ζ {:.3} %, drop {:.2} %; \
             standing f {:.4} Hz, ζ {:.3} %, drop {:.2} %",
            blow.time_s,
            contacts.len(),
            decay.natural_frequency_hz,
            100.0 * decay.damping_ratio,
            drop(decay.natural_frequency_hz),
            still.natural_frequency_hz,
            100.0 * still.damping_ratio,
            drop(still.natural_frequency_hz),
        );
        rows.push([
            contacts.len() as f64,
            decay.natural_frequency_hz,
            decay.damping_ratio,
            still.natural_frequency_hz,
            still.damping_ratio,
        ]);
    }
    let n = rows.len() as f64;
    let mean = |i: usize| rows.iter().map(|r| r[i]).sum::<f64>() / n;
    let sd = |i: usize| {
        let m = mean(i);
        (rows.iter().map(|r| (r[i] - m).powi(2)).sum::<f64>() / (n - 1.0).max(1.0)).sqrt()
    };
    println!(
        "mean ± sd over the {} blows ({:.1} on the deck): walking f {:.4} ± {:.4} Hz (drop \
         {:.2} %), ζ {:.3} ± {:.3} %; standing f {:.4} ± {:.4} Hz (drop {:.2} %), ζ {:.3} ± {:.3} %",
        rows.len(),
        mean(0),
        mean(1),
        sd(1),
        drop(mean(1)),
        100.0 * mean(2),
        100.0 * sd(2),
        mean(3),
        sd(3),
        drop(mean(3)),
        100.0 * mean(4),
        100.0 * sd(4),
    );
    Ok(())
}
