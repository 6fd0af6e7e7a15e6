//! The paper's solution procedure (Fig. 5): step by step, each step with the contact fixed at
//! the footfall, the state at the end of one step the initial condition of the next.
//!
//! `options`: what the solver is asked for; `configuration`: each contact configuration's
//! engine and projections, built ahead in chains or carried over; `cache`: the decompositions
//! it keeps; `impulse`: force impulses on the deck; here, the events, the propagation between
//! them and the transfer of the state at each.

mod cache;
mod configuration;
mod impulse;
mod options;
mod structured;

use crate::exact::ModalChannel;
use crate::system::{Contact, CoupledSystem, StateLayout};
pub use cache::CACHE_BUDGET_BYTES;
use cache::{Cached, Lineage};
use configuration::{Configuration, Engine, PREBUILD_WINDOW, Projection, starts_chain};
use fe_beam::Bridge;
pub use impulse::Impulse;
use impulse::{Kicks, kick};
use nalgebra::DVector;
pub use options::{Integrator, SolverOptions};
use pbi_param::positive;
use pbi_types::{
    BridgeOperators, Channel, EventRecord, ModelError, ParameterError, Response, SolveStats, Track,
    Walker, record_buffers, require_walkers, samples_before,
};
use std::collections::HashMap;
use std::sync::Arc;

/// An event: (time [s], walker, `Some((position [m], heel-strike velocity [m/s]))` for a
/// footfall, `None` for an exit).
type Event = (f64, usize, Option<(f64, f64)>);

/// A solver for one bridge and one set of options; it caches the configurations it builds
/// (within a memory budget, [`Solver::set_cache_budget_bytes`]), so runs of the same walkers
/// on the same positions (a sweep over pace frequency) reuse them.
pub struct Solver {
    bridge: Bridge,
    ops: BridgeOperators,
    options: SolverOptions,
    response_psi: DVector<f64>,
    /// Participations of the further response points, shared by every configuration.
    points_psi: Arc<[DVector<f64>]>,
    response_position_m: f64,
    cache: HashMap<Lineage, Cached>,
    cache_bytes: usize,
    cache_budget_bytes: usize,
    /// Configurations built ahead (in parallel) for this run and not used yet.
    ahead: HashMap<Lineage, Arc<Configuration>>,
    /// The id the next configuration built gets.
    next_id: u64,
    /// Runs started.
    runs: u64,
    stats: SolveStats,
}

impl Solver {
    /// Prepares a solver; checks the options.
    pub fn new(bridge: &Bridge, options: SolverOptions) -> Result<Solver, ModelError> {
        options.output.check()?;
        match &options.integrator {
            Integrator::Newmark {
                beta,
                gamma,
                time_step_s,
            } => {
                let (beta, gamma) = (*beta, *gamma);
                positive("integrator.time_step_s", *time_step_s)?;
                if !(gamma >= 0.5 && beta >= 0.25 * (0.5 + gamma).powi(2) - 1e-15 && beta <= 0.5) {
                    return Err(ParameterError::new(
                        "integrator.beta",
                        beta,
                        format!(
                            "with γ = {gamma}, unconditional stability needs γ ≥ 1/2 and \
                             (γ + 1/2)²/4 ≤ β ≤ 1/2"
                        ),
                    )
                    .into());
                }
            }
            Integrator::Rk4 { time_step_s } => {
                positive("integrator.time_step_s", *time_step_s)?;
            }
            _ => {}
        }
        let response_position_m = options
            .output
            .check_positions(bridge.line.deck_length_m(), bridge.midspan_m())?;
        let ops = BridgeOperators::new(bridge, options.modes)?;
        let psi_at = |x: f64| -> Result<DVector<f64>, ModelError> {
            Ok(ops.participation(&DVector::from_vec(bridge.interpolation_row(x)?)))
        };
        let response_psi = psi_at(response_position_m)?;
        let points_psi = options
            .output
            .response_positions_m
            .iter()
            .map(|&x| psi_at(x))
            .collect::<Result<Vec<_>, _>>()?
            .into();
        Ok(Solver {
            response_psi,
            points_psi,
            ops,
            bridge: bridge.clone(),
            options,
            response_position_m,
            cache: HashMap::new(),
            cache_bytes: 0,
            cache_budget_bytes: CACHE_BUDGET_BYTES,
            ahead: HashMap::new(),
            next_id: 0,
            runs: 0,
            stats: SolveStats::default(),
        })
    }

    /// The options.
    pub fn options(&self) -> &SolverOptions {
        &self.options
    }

    /// The bridge matrices.
    pub fn operators(&self) -> &BridgeOperators {
        &self.ops
    }

    /// The coupled system for walkers at these positions (`(walker, position [m])`).
    pub fn system(
        &self,
        walkers: &[Walker],
        contacts: &[(usize, f64)],
    ) -> Result<CoupledSystem, ModelError> {
        let contacts = contacts
            .iter()
            .map(|&(walker, position_m)| {
                let row = DVector::from_vec(self.bridge.interpolation_row(position_m)?);
                Ok(Contact {
                    walker,
                    position_m,
                    psi: self.ops.participation(&row),
                    row,
                })
            })
            .collect::<Result<Vec<_>, ModelError>>()?;
        Ok(CoupledSystem::new(
            &self.ops,
            walkers,
            contacts,
            self.response_psi.clone(),
            self.points_psi.clone(),
            self.options
                .output
                .include_weight
                .then_some(self.options.output.gravity_m_s2),
        ))
    }

    fn step_s(&self) -> f64 {
        1.0 / self.options.output.sample_rate_hz
    }

    /// Simulates the walkers crossing the bridge, then the free vibration.
    pub fn run(&mut self, walkers: &[Walker]) -> Result<Response, ModelError> {
        self.run_with_impulses(walkers, &[])
    }

    /// [`Solver::run`] with force impulses on the deck besides the walkers ([`Impulse`]).
    pub fn run_with_impulses(
        &mut self,
        walkers: &[Walker],
        impulses: &[Impulse],
    ) -> Result<Response, ModelError> {
        require_walkers(walkers)?;
        self.check_walkers(walkers)?;
        let fs = self.options.output.sample_rate_hz;
        let channels = self.options.output.channels(walkers.len(), true);
        self.check_channels(&channels, walkers.len())?;
        let end = walkers.iter().map(|w| w.exit_time_s).fold(0.0, f64::max)
            + self.options.output.free_vibration_s;
        let (samples, mut data) = record_buffers(end, fs, channels.len())?;
        let mut kicks = self.kicks(impulses, end)?;
        self.check_steps(samples)?;
        let structured = match self.options.integrator {
            Integrator::Structured => true,
            Integrator::Auto => {
                let (exact, structured) = self.estimated_costs_s(walkers, samples);
                structured < exact
            }
            _ => false,
        };
        if structured {
            return self.run_structured(walkers, &mut kicks, channels, (samples, data), end);
        }
        // (A structured run builds no configurations: the cache ages by the exact engine's
        // runs alone.)
        self.runs += 1;
        let previous = self.runs - 1;
        self.drop_cached(|c| c.last_run >= previous);
        self.ahead.clear();
        let mut tracks = empty_tracks(walkers, fs);

        let (events, groups, mut sets) = event_groups(walkers);

        let n = self.ops.modes;
        let mut contacts: Vec<(usize, f64)> = Vec::new();
        let bridge_only = StateLayout {
            modes: n,
            walkers: 0,
        };
        let mut x = DVector::<f64>::zeros(bridge_only.size());
        let mut config = self.configuration(walkers, &contacts, &channels, None)?;
        let mut t = 0.0;
        let mut next_sample = 0usize;
        let mut records = Vec::new();
        let mut buffers = Buffers::default();
        self.stats.events = 0;
        self.stats.series_steps = 0;
        for (g, group) in groups.iter().enumerate() {
            // For configurations of several walkers, or any on a deck whose damping is not
            // diagonal (one walker's otherwise takes microseconds by the secular equation;
            // handing such work to other threads and back costs more, measured in
            // BENCHMARKS.md); on one thread as well, so that the chains of carried
            // decompositions, and with them the response, are the same on any number.
            let window = &sets[g..(g + PREBUILD_WINDOW).min(sets.len())];
            let general = |set: &Vec<(usize, f64)>| {
                set.len() > 1 || (!set.is_empty() && self.ops.diagonal_damping.is_none())
            };
            if g % PREBUILD_WINDOW == 0 && window.iter().any(general) {
                self.prebuild(walkers, window, g, &channels, &config)?;
            }
            let te = events[group.start].0;
            // (An impulse at the event's instant acts before it.)
            self.propagate_to(
                &config,
                walkers,
                &channels,
                &mut x,
                (&mut t, &mut next_sample),
                (te, samples_before(te, fs).min(samples)),
                &mut kicks,
                &mut data,
                &mut buffers,
                (&contacts, &mut tracks),
            )?;
            let before = self
                .options
                .record_events
                .then(|| (x.clone(), contacts.clone()));
            let new_contacts = std::mem::take(&mut sets[g]);
            let parent = (!starts_chain(g)).then_some(&config);
            let next_config = self.configuration(walkers, &new_contacts, &channels, parent)?;
            x = self.transfer(&config, &next_config, walkers, &x, &events[group.clone()]);
            if let Some((before, contacts_before)) = before {
                records.push(EventRecord {
                    time_s: te,
                    before: before.iter().copied().collect(),
                    after: x.iter().copied().collect(),
                    contacts_before,
                    contacts_after: new_contacts.clone(),
                });
            }
            contacts = new_contacts;
            config = next_config;
            self.stats.events += 1;
        }
        self.propagate_to(
            &config,
            walkers,
            &channels,
            &mut x,
            (&mut t, &mut next_sample),
            (end, samples),
            &mut kicks,
            &mut data,
            &mut buffers,
            (&contacts, &mut tracks),
        )?;
        let response = self.response(walkers, channels, (samples, data), tracks, records);
        response.check_finite()?;
        Ok(response)
    }

    /// Checks the walkers for a run: each valid, its footfalls on the deck, no step shorter
    /// than an output sample.
    fn check_walkers(&self, walkers: &[Walker]) -> Result<(), ModelError> {
        let fs = self.options.output.sample_rate_hz;
        let length = self.bridge.line.deck_length_m();
        for (i, w) in walkers.iter().enumerate() {
            w.validate(i)?;
            for (k, f) in w.footfalls.iter().enumerate() {
                if !(f.position_m.is_finite() && (0.0..=length).contains(&f.position_m)) {
                    return Err(ParameterError::new(
                        format!("walkers[{i}].footfalls[{k}].position_m"),
                        f.position_m,
                        format!("must lie on the deck, [0, {length}] m"),
                    )
                    .into());
                }
            }
            let shortest = w
                .footfalls
                .windows(2)
                .map(|p| p[1].time_s - p[0].time_s)
                .chain([w.exit_time_s - w.footfalls.last().expect("validated").time_s])
                .fold(f64::INFINITY, f64::min);
            if shortest < 1.0 / fs {
                return Err(ParameterError::new(
                    format!("walkers[{i}].pace_frequency_hz"),
                    1.0 / shortest,
                    format!(
                        "a step ({shortest:e} s) is shorter than one output sample (1/{fs} s): \
                         the pace frequency must be below the sample rate {fs} Hz"
                    ),
                )
                .into());
            }
        }
        Ok(())
    }

    /// Checks that every walker channel names one of the run's walkers (the point channels are
    /// checked with the options, `OutputOptions::check`).
    fn check_channels(&self, channels: &[Channel], walkers: usize) -> Result<(), ModelError> {
        for (i, channel) in channels.iter().enumerate() {
            if let Channel::ContactForce(w) | Channel::BodyAccel(w) = *channel
                && w >= walkers
            {
                return Err(ParameterError::new(
                    format!("output.channels[{i}]"),
                    format!("{channel:?}"),
                    format!("must name one of the run's {walkers} walkers, numbered from 0"),
                )
                .into());
            }
        }
        Ok(())
    }

    /// The impulses as jumps of the modal velocities, in time order, checked to lie on the deck
    /// and within the run (which ends at `end` \[s\]).
    fn kicks(&self, impulses: &[Impulse], end: f64) -> Result<Kicks, ModelError> {
        let length = self.bridge.line.deck_length_m();
        let mut kicks: Vec<(f64, DVector<f64>)> = Vec::with_capacity(impulses.len());
        for (i, imp) in impulses.iter().enumerate() {
            imp.check(i, length)?;
            if imp.time_s >= end {
                return Err(ParameterError::new(
                    format!("impulses[{i}].time_s"),
                    imp.time_s,
                    format!("must lie within the run, [0, {end}) s"),
                )
                .into());
            }
            kicks.push((
                imp.time_s,
                self.participation_at(imp.position_m)? * imp.impulse_n_s,
            ));
        }
        kicks.sort_by(|a, b| a.0.total_cmp(&b.0));
        Ok(kicks.into_iter().peekable())
    }

    /// The integration steps of a stepping integrator over `samples` output samples, checked
    /// against their budget.
    fn check_steps(&self, samples: usize) -> Result<(), ModelError> {
        let fs = self.options.output.sample_rate_hz;
        if let Integrator::Newmark { time_step_s, .. } | Integrator::Rk4 { time_step_s } =
            &self.options.integrator
        {
            let substeps = (1.0 / fs / time_step_s * (1.0 - 1e-12)).ceil().max(1.0);
            pbi_param::limits::STEPS.check(
                "integrator.time_step_s",
                pbi_param::Num(*time_step_s),
                samples as f64 * substeps,
                &format!(
                    "{samples} samples × {substeps} steps each; lengthen the step (the exact \
                     integrator needs none)"
                ),
            )?;
        }
        Ok(())
    }

    /// The response of a run: the recorded channels (a contact force zero while its walker is
    /// off the deck), the tracks, the times on the deck, the event records and the counters.
    fn response(
        &self,
        walkers: &[Walker],
        channels: Vec<Channel>,
        (samples, mut data): (usize, Vec<Vec<f64>>),
        tracks: Vec<Track>,
        records: Vec<EventRecord>,
    ) -> Response {
        let fs = self.options.output.sample_rate_hz;
        for (c, ch) in channels.iter().enumerate() {
            if let Channel::ContactForce(w) = ch {
                for (i, v) in data[c].iter_mut().enumerate() {
                    if tracks[*w].at(i).is_none() {
                        *v = 0.0;
                    }
                }
            }
        }
        Response {
            sample_rate_hz: fs,
            samples,
            channels,
            data,
            contact_tracks: tracks,
            on_deck_s: walkers
                .iter()
                .map(|w| (w.entry_time_s(), w.exit_time_s))
                .collect(),
            response_position_m: self.response_position_m,
            response_positions_m: self.options.output.response_positions_m.clone(),
            events: records,
            stats: self.stats.clone(),
        }
    }

    /// The state after an event group: the bridge carried over, walkers that stay keep (w, ẇ)
    /// (adjusted for continuity when asked), walkers that enter start at w = 0 (or the static
    /// compression with weight) at rest, then each footfall applies the heel-strike rule.
    fn transfer(
        &self,
        from: &Configuration,
        to: &Configuration,
        walkers: &[Walker],
        x: &DVector<f64>,
        group: &[Event],
    ) -> DVector<f64> {
        let n = self.ops.modes;
        let layout = to.system.layout();
        let bridge = layout.bridge_states();
        let mut out = DVector::<f64>::zeros(layout.size());
        out.rows_mut(0, bridge).copy_from(&x.rows(0, bridge));
        for (p, contact) in to.system.contacts.iter().enumerate() {
            let i = layout.w(p);
            let walker = &walkers[contact.walker];
            let (mut w, mut v) = match from.system.walker_offset(contact.walker) {
                Some(j) => (x[j], x[j + 1]),
                None => self.entry_state(walker),
            };
            if self.options.continuous_body_motion
                && let Some(j) = from.system.walker_offset(contact.walker)
            {
                let old = &from.system.contacts[from.system.layout().walker_of_state(j)].psi;
                let dr = old - &contact.psi;
                w += dr.dot(&x.rows(0, n));
                v += dr.dot(&x.rows(n, n));
            }
            if let Some(kick) = heel_strike(group, contact.walker) {
                v = walker.rule.apply(v, kick);
            }
            out[i] = w;
            out[i + 1] = v;
        }
        out
    }

    /// The modal participation ψ = Φᵀ r(x) of a point of the deck at `position_m` \[m\].
    fn participation_at(&self, position_m: f64) -> Result<DVector<f64>, ModelError> {
        let row = DVector::from_vec(self.bridge.interpolation_row(position_m)?);
        Ok(self.ops.participation(&row))
    }

    /// The relative state (w, ẇ) of a walker entering the deck: at rest, at w = 0 or at the
    /// static compression when the weight is included.
    fn entry_state(&self, walker: &Walker) -> (f64, f64) {
        let output = &self.options.output;
        match output.include_weight {
            true => (
                walker.pedestrian.static_displacement_m(output.gravity_m_s2),
                0.0,
            ),
            false => (0.0, 0.0),
        }
    }

    /// Propagates `x` from `*t` to `until`, writing the samples before `stop` (advancing `*t`
    /// and `*next_sample` and the contacts' tracks), and on the way applies every impulse of
    /// `kicks` at or before `until` (each its jump `dv` at its instant).
    #[allow(clippy::too_many_arguments)]
    fn propagate_to(
        &self,
        config: &Configuration,
        walkers: &[Walker],
        channels: &[Channel],
        x: &mut DVector<f64>,
        (t, next_sample): (&mut f64, &mut usize),
        (until, stop): (f64, usize),
        kicks: &mut Kicks,
        data: &mut [Vec<f64>],
        buffers: &mut Buffers,
        (contacts, tracks): (&[(usize, f64)], &mut [Track]),
    ) -> Result<(), ModelError> {
        let fs = self.options.output.sample_rate_hz;
        let mut to = |t_b: f64, stop: usize, x: &mut DVector<f64>, data: &mut [Vec<f64>]| {
            self.segment(
                config,
                walkers,
                channels,
                x,
                *t,
                t_b,
                *next_sample..stop,
                data,
                buffers,
            )?;
            fill_positions(contacts, tracks, *next_sample..stop);
            *next_sample = stop;
            *t = t_b;
            Ok::<(), ModelError>(())
        };
        while let Some((ti, dv)) = kicks.next_if(|k| k.0 <= until) {
            to(ti, samples_before(ti, fs).min(stop), x, data)?;
            kick(&config.system, x, &dv);
        }
        to(until, stop, x, data)
    }

    /// Propagates `x` from `t_a` to `t_b`, writing the samples in `range` (all with
    /// `t_a ≤ tₛ < t_b`, or ≤ t_b for the last segment).
    #[allow(clippy::too_many_arguments)]
    fn segment(
        &self,
        config: &Configuration,
        walkers: &[Walker],
        channels: &[Channel],
        x: &mut DVector<f64>,
        t_a: f64,
        t_b: f64,
        range: std::ops::Range<usize>,
        data: &mut [Vec<f64>],
        buffers: &mut Buffers,
    ) -> Result<(), ModelError> {
        let fs = self.options.output.sample_rate_hz;
        // A cached configuration built for other channels projects the missing ones here.
        let missing: Vec<Option<Projection>> = channels
            .iter()
            .map(|c| match config.projections.contains_key(c) {
                true => None,
                false => config.project(*c, walkers),
            })
            .collect();
        let rows: Vec<Option<&Projection>> = channels
            .iter()
            .zip(&missing)
            .map(|(c, m)| config.projections.get(c).or(m.as_ref()))
            .collect();
        let mut xt = &*x - &config.equilibrium;
        match &config.engine {
            Engine::Modal { modal, mu } => {
                let mut q = modal.to_modal(&xt);
                if !range.is_empty() {
                    let mut q0 = q.clone();
                    modal.advance(&mut q0, range.start as f64 / fs - t_a);
                    for (c, row) in rows.iter().enumerate() {
                        let out = &mut data[c][range.clone()];
                        match row {
                            Some(p) => {
                                buffers.channel.load(&p.weights, &q0, mu);
                                buffers.channel.run(p.constant, out);
                            }
                            None => out.fill(f64::NAN),
                        }
                    }
                }
                modal.advance(&mut q, t_b - t_a);
                xt = modal.from_modal(&q);
            }
            Engine::Stepped(engine) => {
                let mut t = t_a;
                for s in range.clone() {
                    let ts = s as f64 / fs;
                    engine.advance(&mut xt, ts - t)?;
                    t = ts;
                    for (c, row) in rows.iter().enumerate() {
                        data[c][s] = match row {
                            Some(p) => p.row.dot(&xt) + p.constant,
                            None => f64::NAN,
                        };
                    }
                }
                engine.advance(&mut xt, t_b - t)?;
            }
        }
        *x = xt + &config.equilibrium;
        Ok(())
    }
}

#[derive(Default)]
struct Buffers {
    channel: ModalChannel,
}

/// The events of a run in time order (walker order at the same instant), the groups of
/// simultaneous ones, and the contacts after each group: known before the run, so that the
/// configurations can be built ahead, in parallel.
#[allow(clippy::type_complexity)]
fn event_groups(
    walkers: &[Walker],
) -> (
    Vec<Event>,
    Vec<std::ops::Range<usize>>,
    Vec<Vec<(usize, f64)>>,
) {
    // Events: (time, walker, Some((position, heel-strike velocity)) for a footfall, None for
    // an exit).
    let mut events: Vec<Event> = Vec::new();
    for (i, w) in walkers.iter().enumerate() {
        let kick = w.pedestrian.heel_strike_velocity_m_per_s;
        events.extend(w.footfalls.iter().map(|f| {
            let v = f.heel_strike_velocity_m_per_s.unwrap_or(kick);
            (f.time_s, i, Some((f.position_m, v)))
        }));
        events.push((w.exit_time_s, i, None));
    }
    events.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));

    // The contacts after each group of simultaneous events: known before the run, so the
    // configurations can be built ahead, in parallel.
    let mut groups: Vec<std::ops::Range<usize>> = Vec::new();
    let mut sets: Vec<Vec<(usize, f64)>> = Vec::new();
    let mut contacts: Vec<(usize, f64)> = Vec::new();
    let mut e = 0;
    while e < events.len() {
        let start = e;
        while e < events.len() && events[e].0 == events[start].0 {
            let (_, w, pos) = events[e];
            contacts.retain(|c| c.0 != w);
            if let Some((p, _)) = pos {
                contacts.push((w, p));
            }
            e += 1;
        }
        contacts.sort_by_key(|c| c.0);
        groups.push(start..e);
        sets.push(contacts.clone());
    }

    (events, groups, sets)
}

/// The heel-strike velocity of `walker`'s footfall in an event group, if it has one there.
fn heel_strike(group: &[Event], walker: usize) -> Option<f64> {
    group
        .iter()
        .find(|e| e.1 == walker && e.2.is_some())
        .and_then(|e| e.2)
        .map(|(_, kick)| kick)
}

/// One empty track per walker, each reserved for its one stay on the deck (not grown sample by
/// sample).
fn empty_tracks(walkers: &[Walker], fs: f64) -> Vec<Track> {
    walkers
        .iter()
        .map(|w| Track {
            first_sample: 0,
            position_m: Vec::with_capacity(
                ((w.exit_time_s - w.entry_time_s()) * fs).ceil() as usize + 2,
            ),
        })
        .collect()
}

fn fill_positions(contacts: &[(usize, f64)], out: &mut [Track], range: std::ops::Range<usize>) {
    for &(w, x) in contacts {
        out[w].fill(range.clone(), x);
    }
}
