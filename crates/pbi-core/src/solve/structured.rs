//! The structured integrator ([`Integrator::Structured`](super::Integrator::Structured)): the
//! same events, transfers and outputs as the exact engine, with the state advanced between
//! them by the Taylor series of the matrix exponential applied through the system's structure
//! instead of a decomposition of each configuration.
//!
//! Walkers couple only through the bridge's modes (`system` module docs): with
//! `F_p = k_p w_p + c_p ẇ_p`, the rate of the state is
//!
//! ```text
//! η̈   = −Ω² η − D η̇ + Σ_p ψ_p F_p
//! ẅ_p = −F_p / m_p − ψ_pᵀ η̈ − g·[weight]
//! ```
//!
//! so `A x` costs O(k·P) for P walkers on k modes, never forming A (dense, (2k + 2P)²). The series
//! `x(t + h) = Σⱼ (hA)ʲ x / j!` (with the weight's constant as an augmented state) is summed until
//! two successive terms are below 2⁻⁵² of the state in the scaled norm of
//! [`CoupledSystem::state_scale`](crate::CoupledSystem::state_scale) (ωⱼ ηⱼ, η̇ⱼ, √(k_p/m_p) w_p,
//! ẇ_p), with steps no longer than `STEP_THETA / ρ` (6/ρ) for a bound ρ of the system's rates:
//! exact to rounding, like the eigen-decomposition, at O(k·P) per term. A step ends at every event;
//! the samples inside it are read from the same series. An event rebuilds the contacts (O(k·P)),
//! computing ψ only for a walker that moved or entered: a simulated second of a crowd costs O(k·P)
//! per term and step, where the exact engine's decompositions grow with the cube of the walkers on
//! the deck.

use super::impulse::Kicks;
use super::{Event, Solver, empty_tracks, event_groups, heel_strike};
use nalgebra::DVector;
use pbi_types::{Channel, EventRecord, ModelError, Response, Track, Walker, samples_before};

/// Largest `ρ h` of one series: 40 terms there (`series_terms`), 6.7 per unit of `ρ h` against
/// 12.5 at 2. The largest term was measured at 63–72 times the state on crowds (up to 2080 on
/// extreme bodies: the scaled norm is no energy norm), which bounds the rounding of a step at
/// some hundred ulps there. Measured on the paper's beam (ρh = 2.7 at 1 kHz): 6 takes 43 % less
/// time than 2, with the same agreement with the matrix exponential.
const STEP_THETA: f64 = 6.0;

/// Terms of one series before its step is halved (a bound ρ the coupling exceeded).
const MOST_TERMS: usize = 60;

/// Relative size of the last two terms summed.
const TERM_TOLERANCE: f64 = f64::EPSILON;

/// `a·b` in four interleaved partial sums (so that it vectorises; the order is fixed, so the
/// result is the same on every run).
fn dot(a: &[f64], b: &[f64]) -> f64 {
    let (mut s, n) = ([0.0f64; 4], a.len().min(b.len()));
    let (ca, cb) = (a[..n].chunks_exact(4), b[..n].chunks_exact(4));
    let (ra, rb) = (ca.remainder(), cb.remainder());
    for (x, y) in ca.zip(cb) {
        for l in 0..4 {
            s[l] += x[l] * y[l];
        }
    }
    let tail: f64 = ra.iter().zip(rb).map(|(x, y)| x * y).sum();
    (s[0] + s[1]) + (s[2] + s[3]) + tail
}

/// The bridge's damping in modal coordinates.
enum ModalDamping {
    Diagonal(Vec<f64>),
    /// Row-major k × k.
    Full(Vec<f64>),
}

/// The walkers on the deck, in walker order, with what the rate needs of each, stored by
/// field (`psi[j][p]`: mode j, place p) so that the sums over walkers run contiguously.
#[derive(Default, Clone)]
struct Contacts {
    walker: Vec<usize>,
    position_m: Vec<f64>,
    psi: Vec<Vec<f64>>,
    stiffness: Vec<f64>,
    damping: Vec<f64>,
    inverse_mass: Vec<f64>,
    omega: Vec<f64>,
}

impl Contacts {
    fn len(&self) -> usize {
        self.walker.len()
    }

    fn psi_of(&self, p: usize) -> impl Iterator<Item = f64> + '_ {
        self.psi.iter().map(move |m| m[p])
    }
}

/// The coupled system of the current configuration, by its parts.
struct Crowd<'a> {
    modes: usize,
    omega: &'a [f64],
    omega_squared: Vec<f64>,
    damping: ModalDamping,
    gravity_m_s2: Option<f64>,
    contacts: Contacts,
    /// The scale of each state in the norm of the series' terms.
    scale: Vec<f64>,
    /// A bound of the system's rates ρ \[1/s\].
    rate_bound: f64,
}

/// What a rate computes on the way: the walkers' forces F_p, the modal accelerations η̈ and
/// each walker's ψ_pᵀ η̈.
#[derive(Default)]
struct Rate {
    force: Vec<f64>,
    accel: Vec<f64>,
    along: Vec<f64>,
}

/// Work space of the series and of the samples.
#[derive(Default)]
struct Work {
    term: Vec<f64>,
    next: Vec<f64>,
    start: Vec<f64>,
    /// The parts of the last rate.
    parts: Rate,
    /// Each term's outputs (`width` a term, in the order of [`Run::term_outputs`]): a sample
    /// inside the step is the polynomial `Σⱼ (τ/h)ʲ cⱼ` of these.
    outputs: Vec<f64>,
    /// Steps summed.
    steps: usize,
}

impl Crowd<'_> {
    /// `y = A x + constant·b`, keeping the walkers' forces and the modal accelerations η̈.
    fn rate(&self, x: &[f64], y: &mut [f64], work: &mut Rate, constant: f64) {
        let k = self.modes;
        let c = &self.contacts;
        let places = c.len();
        let (eta, rest) = x.split_at(k);
        let (eta_dot, bodies) = rest.split_at(k);
        let Rate {
            force,
            accel,
            along,
        } = work;
        force.resize(places, 0.0);
        accel.resize(k, 0.0);
        along.clear();
        along.resize(places, 0.0);
        for ((f, b), (s, d)) in force
            .iter_mut()
            .zip(bodies.chunks_exact(2))
            .zip(c.stiffness.iter().zip(&c.damping))
        {
            *f = s * b[0] + d * b[1];
        }
        for j in 0..k {
            let mut a = -self.omega_squared[j] * eta[j];
            match &self.damping {
                ModalDamping::Diagonal(d) => a -= d[j] * eta_dot[j],
                ModalDamping::Full(d) => a -= dot(&d[j * k..(j + 1) * k], eta_dot),
            }
            a += dot(&c.psi[j], force);
            accel[j] = a;
            // ψ_pᵀ η̈ for every walker, mode by mode.
            for (g, s) in along.iter_mut().zip(&c.psi[j]) {
                *g += s * a;
            }
        }
        y[..k].copy_from_slice(eta_dot);
        y[k..2 * k].copy_from_slice(accel);
        let g = constant * self.gravity_m_s2.unwrap_or(0.0);
        for ((out, b), ((f, im), along)) in y[2 * k..]
            .chunks_exact_mut(2)
            .zip(bodies.chunks_exact(2))
            .zip(force.iter().zip(&c.inverse_mass).zip(along.iter()))
        {
            out[0] = b[1];
            out[1] = -f * im - along - g;
        }
    }

    /// The state's size in the series' norm.
    fn norm(&self, x: &[f64]) -> f64 {
        x.iter()
            .zip(&self.scale)
            .fold(0.0f64, |m, (v, s)| m.max((v * s).abs()))
    }

    /// Recomputes the scale of each state and the bound of the rates after the contacts
    /// changed.
    fn refresh(&mut self) {
        let k = self.modes;
        let c = &self.contacts;
        self.scale.clear();
        self.scale.extend_from_slice(self.omega);
        self.scale.extend(std::iter::repeat_n(1.0, k));
        for &w in &c.omega {
            self.scale.extend([w, 1.0]);
        }
        let largest = |v: &[f64]| v.iter().fold(0.0f64, |m, x| m.max(x.abs()));
        let bridge_damping = match &self.damping {
            ModalDamping::Diagonal(d) => largest(d),
            ModalDamping::Full(d) => (0..k)
                .map(|j| d[j * k..(j + 1) * k].iter().map(|x| x.abs()).sum::<f64>())
                .fold(0.0, f64::max),
        };
        // The walkers' stiffness and damping seen by each mode: Σ_p k_p ψ_pj², Σ_p c_p ψ_pj².
        let (mut added_stiffness, mut added_damping) = (0.0f64, 0.0f64);
        for psi in &c.psi {
            let s = psi
                .iter()
                .zip(&c.stiffness)
                .map(|(s, k)| k * s * s)
                .sum::<f64>();
            let d = psi
                .iter()
                .zip(&c.damping)
                .map(|(s, c)| c * s * s)
                .sum::<f64>();
            added_stiffness = added_stiffness.max(s);
            added_damping = added_damping.max(d);
        }
        // Each walker's own: k_p/m_p + k_p |ψ_p|², c_p/m_p + c_p |ψ_p|² (its row holds −ψ_pᵀ η̈).
        let (mut walker_stiffness, mut walker_damping) = (0.0f64, 0.0f64);
        for p in 0..c.len() {
            let psi2: f64 = c.psi_of(p).map(|s| s * s).sum();
            walker_stiffness =
                walker_stiffness.max(c.stiffness[p] * c.inverse_mass[p] + c.stiffness[p] * psi2);
            walker_damping =
                walker_damping.max(c.damping[p] * c.inverse_mass[p] + c.damping[p] * psi2);
        }
        let bridge_stiffness = largest(self.omega).powi(2) + added_stiffness;
        self.rate_bound = bridge_stiffness.max(walker_stiffness).sqrt()
            + (bridge_damping + added_damping).max(walker_damping);
    }
}

/// Where the samples of each channel come from.
#[derive(Default)]
struct Outputs {
    /// (channel, `None` for the response point or `Some(i)` for further point i, quantity).
    deck: Vec<(usize, Option<usize>, Quantity)>,
    /// Per walker, its contact force's channel and its body acceleration's.
    force: Vec<Option<usize>>,
    body: Vec<Option<usize>>,
}

#[derive(Clone, Copy)]
enum Quantity {
    Displacement,
    Velocity,
    Acceleration,
}

impl Outputs {
    fn new(channels: &[Channel], walkers: usize) -> Outputs {
        let mut out = Outputs {
            force: vec![None; walkers],
            body: vec![None; walkers],
            ..Outputs::default()
        };
        for (c, channel) in channels.iter().enumerate() {
            use Quantity::*;
            match *channel {
                Channel::ResponseDisplacement => out.deck.push((c, None, Displacement)),
                Channel::ResponseVelocity => out.deck.push((c, None, Velocity)),
                Channel::ResponseAccel => out.deck.push((c, None, Acceleration)),
                Channel::PointDisplacement(i) => out.deck.push((c, Some(i), Displacement)),
                Channel::PointVelocity(i) => out.deck.push((c, Some(i), Velocity)),
                Channel::PointAccel(i) => out.deck.push((c, Some(i), Acceleration)),
                Channel::ContactForce(w) => out.force[w] = Some(c),
                Channel::BodyAccel(w) => out.body[w] = Some(c),
            }
        }
        out
    }
}

/// The run in progress: the configuration, the state and where the samples go.
struct Run<'a> {
    crowd: Crowd<'a>,
    outputs: Outputs,
    response_psi: &'a [f64],
    points_psi: &'a [DVector<f64>],
    fs: f64,
    x: Vec<f64>,
    t: f64,
    next_sample: usize,
    data: Vec<Vec<f64>>,
    tracks: Vec<Track>,
    work: Work,
}

impl Run<'_> {
    /// Propagates to `until`, writing the samples before `stop` and applying on the way every
    /// impulse at or before `until`.
    fn to(&mut self, (until, stop): (f64, usize), kicks: &mut Kicks) -> Result<(), ModelError> {
        while let Some((ti, dv)) = kicks.next_if(|k| k.0 <= until) {
            self.segment(ti, samples_before(ti, self.fs).min(stop))?;
            self.kick(&dv);
        }
        self.segment(until, stop)
    }

    /// Propagates to `t_b`, writing the samples from the next one to `stop` (excluded), in
    /// equal steps of at most `STEP_THETA / ρ`.
    fn segment(&mut self, t_b: f64, stop: usize) -> Result<(), ModelError> {
        let c = &self.crowd.contacts;
        let range = self.next_sample..stop.max(self.next_sample);
        for (&w, &x) in c.walker.iter().zip(&c.position_m) {
            self.tracks[w].fill(range.clone(), x);
        }
        let (start, span) = (self.t, t_b - self.t);
        let steps = (span * self.crowd.rate_bound / STEP_THETA).ceil().max(1.0) as usize;
        for i in 0..steps {
            let end = match i + 1 == steps {
                true => t_b,
                false => start + span * (i + 1) as f64 / steps as f64,
            };
            self.step(end, stop)?;
        }
        Ok(())
    }

    /// One step of the series from `self.t` to `end`, writing on the way the samples before
    /// `stop` at or before `end`; a step the series does not converge in is halved.
    fn step(&mut self, end: f64, stop: usize) -> Result<(), ModelError> {
        let (t0, h) = (self.t, end - self.t);
        let fs = self.fs;
        let first = self.next_sample;
        let mut last = first;
        while last < stop && last as f64 / fs <= end {
            last += 1;
        }
        let work = &mut self.work;
        work.start.clear();
        work.start.extend_from_slice(&self.x);
        if !self.series(h, last > first)? {
            if !(h > 1e-9) {
                return Err(ModelError::Numerical(format!(
                    "the structured integrator's series did not converge in a step of {h:e} s"
                )));
            }
            self.x.copy_from_slice(&self.work.start);
            self.step(t0 + 0.5 * h, stop)?;
            return self.step(end, stop);
        }
        self.write_samples(t0, h, first..last);
        self.next_sample = last;
        self.t = end;
        Ok(())
    }

    /// Sums the series of a step of `h` into the state, keeping each term's outputs when
    /// `record`; false when it did not converge.
    fn series(&mut self, h: f64, record: bool) -> Result<bool, ModelError> {
        let crowd = &self.crowd;
        let work = &mut self.work;
        let n = self.x.len();
        work.steps += 1;
        work.outputs.clear();
        work.term.clear();
        work.term.extend_from_slice(&self.x);
        work.next.resize(n, 0.0);
        let mut reference = crowd.norm(&self.x);
        let mut small = false;
        for j in 1..=MOST_TERMS {
            crowd.rate(
                &work.term,
                &mut work.next,
                &mut work.parts,
                if j == 1 { 1.0 } else { 0.0 },
            );
            if record {
                Self::term_outputs(
                    crowd,
                    &self.outputs,
                    (self.response_psi, self.points_psi),
                    &work.term,
                    &work.parts,
                    j == 1,
                    &mut work.outputs,
                );
            }
            if h == 0.0 {
                return Ok(true);
            }
            let factor = h / j as f64;
            let mut size = 0.0f64;
            for ((xi, t), s) in self
                .x
                .iter_mut()
                .zip(work.next.iter_mut())
                .zip(&crowd.scale)
            {
                *t *= factor;
                size = size.max((*t * s).abs());
                *xi += *t;
            }
            std::mem::swap(&mut work.term, &mut work.next);
            // (The first term's size is the reference too: a state at rest with a weight.)
            if j == 1 {
                reference = reference.max(size);
            }
            if !size.is_finite() {
                return Err(ModelError::Numerical(format!(
                    "the structured integrator's series left the finite numbers in a step of \
                     {h:e} s (term {j})"
                )));
            }
            let now_small = size <= TERM_TOLERANCE * reference;
            if small && now_small {
                return Ok(true);
            }
            small = now_small;
            if j == 1 && reference == 0.0 {
                return Ok(true);
            }
        }
        Ok(false)
    }
    /// Appends the outputs of one term of the series (a state `term`, the parts of its rate):
    /// each deck channel, then each walker's channels in the order of the places on the deck
    /// (its contact force F_p, its body's acceleration ψ_pᵀ η̈ + ẅ_p = −F_p/m_p − g, the
    /// weight's constant in the first term only).
    fn term_outputs(
        crowd: &Crowd<'_>,
        outputs: &Outputs,
        (response_psi, points_psi): (&[f64], &[DVector<f64>]),
        term: &[f64],
        parts: &Rate,
        first: bool,
        into: &mut Vec<f64>,
    ) {
        let k = crowd.modes;
        for &(_, point, quantity) in &outputs.deck {
            let psi = match point {
                None => response_psi,
                Some(i) => points_psi[i].as_slice(),
            };
            into.push(match quantity {
                Quantity::Displacement => dot(psi, &term[..k]),
                Quantity::Velocity => dot(psi, &term[k..2 * k]),
                Quantity::Acceleration => dot(psi, &parts.accel),
            });
        }
        let g = match first {
            true => crowd.gravity_m_s2.unwrap_or(0.0),
            false => 0.0,
        };
        let c = &crowd.contacts;
        for (p, &w) in c.walker.iter().enumerate() {
            if outputs.force[w].is_some() {
                into.push(parts.force[p]);
            }
            if outputs.body[w].is_some() {
                into.push(-parts.force[p] * c.inverse_mass[p] - g);
            }
        }
    }

    /// Writes the samples `range` of a step of `h` from `t0` as the polynomials of its terms'
    /// outputs in `(tₛ − t0)/h`; a walker's channels while it is on the deck (NaN elsewhere, as
    /// the buffers start).
    fn write_samples(&mut self, t0: f64, h: f64, range: std::ops::Range<usize>) {
        if range.is_empty() {
            return;
        }
        let c = &self.crowd.contacts;
        let mut columns: Vec<usize> = self.outputs.deck.iter().map(|d| d.0).collect();
        for &w in &c.walker {
            columns.extend(self.outputs.force[w]);
            columns.extend(self.outputs.body[w]);
        }
        let width = columns.len();
        let values = &self.work.outputs;
        let terms = values.len() / width.max(1);
        for s in range {
            let u = match h > 0.0 {
                true => ((s as f64 / self.fs - t0) / h).clamp(0.0, 1.0),
                false => 0.0,
            };
            for (i, &col) in columns.iter().enumerate() {
                let mut v = 0.0;
                for j in (0..terms).rev() {
                    v = v * u + values[j * width + i];
                }
                self.data[col][s] = v;
            }
        }
    }

    /// An impulse's jump of the modal velocities `dv`: the deck's, and each walker's velocity
    /// relative to its contact by `−ψ_pᵀ dv` (`impulse::kick`).
    fn kick(&mut self, dv: &DVector<f64>) {
        let k = self.crowd.modes;
        for (j, d) in dv.iter().enumerate() {
            self.x[k + j] += d;
        }
        let c = &self.crowd.contacts;
        for p in 0..c.len() {
            let jump: f64 = c.psi_of(p).zip(dv.iter()).map(|(s, d)| s * d).sum();
            self.x[2 * k + 2 * p + 1] -= jump;
        }
    }
}

/// The estimate of [`Solver::estimated_costs_s`], fitted to times measured on the project's
/// 2-core machine by the `engine_choice` example (BENCHMARKS.md, session 20): seconds per term
/// of the series per unit of `(4k + 10)·P` (the rate's products) and per walker (the rest), the
/// exact engine's per configuration per state cubed, and per sample per state.
const STRUCTURED_S_PER_TERM: f64 = 0.25e-9;
const STRUCTURED_S_PER_TERM_WALKER: f64 = 8e-9;
const EXACT_S_PER_STATE_CUBED: f64 = 1.1e-9;
const EXACT_S_PER_SAMPLE_STATE: f64 = 13e-9;

/// Terms of a series of `ρh = theta` summed: the first j with θʲ/j! below the tolerance, and
/// one more (two small terms end it).
fn series_terms(theta: f64) -> f64 {
    let (mut size, mut j) = (1.0f64, 0);
    while size > TERM_TOLERANCE && j < MOST_TERMS {
        j += 1;
        size *= theta / j as f64;
    }
    (j + 1) as f64
}

impl Solver {
    /// Estimates of a run's time \[s\] by the exact engine and by the structured integrator,
    /// from its inputs alone (what [`Integrator::Auto`](super::Integrator::Auto) compares):
    /// the exact engine decomposes a configuration of n = 2k + 2P states at each footfall
    /// (∝ n³) and writes each sample from n modal coordinates; the structured integrator sums
    /// a series between footfalls (in steps of at most 6/ρ), each term ∝ k·P, with terms set
    /// by the fastest rate ρ against the step. P is the mean of the walkers on the deck over
    /// the run.
    /// With at most one walker on the deck at a time, the exact engine's secular equation
    /// takes microseconds per configuration: the structured estimate is then infinite.
    pub fn estimated_costs_s(&self, walkers: &[Walker], samples: usize) -> (f64, f64) {
        let fs = self.options.output.sample_rate_hz;
        let k = self.ops.modes as f64;
        let mut changes: Vec<(f64, i32)> = walkers
            .iter()
            .flat_map(|w| [(w.entry_time_s(), 1), (w.exit_time_s, -1)])
            .collect();
        changes.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
        let most = changes
            .iter()
            .scan(0i32, |on, c| {
                *on += c.1;
                Some(*on)
            })
            .max()
            .unwrap_or(0);
        let duration_s = samples as f64 / fs;
        let walker_s: f64 = walkers
            .iter()
            .map(|w| w.exit_time_s - w.entry_time_s())
            .sum();
        let on_deck = walker_s / duration_s.max(1.0 / fs);
        let events: f64 = walkers.iter().map(|w| w.footfalls.len() as f64 + 1.0).sum();
        let rate = self.rate_estimate(walkers);
        // A step ends at every event and is at most STEP_THETA / ρ long.
        let steps = events + duration_s * rate / STEP_THETA;
        let terms = series_terms(rate * duration_s / steps.max(1.0));
        let full_damping = match self.ops.diagonal_damping {
            Some(_) => 0.0,
            None => k * k,
        };
        let structured = steps
            * terms
            * (((4.0 * k + 10.0) * on_deck + 4.0 * k + full_damping) * STRUCTURED_S_PER_TERM
                + on_deck * STRUCTURED_S_PER_TERM_WALKER);
        let states = 2.0 * k + 2.0 * on_deck;
        let exact = events * states.powi(3) * EXACT_S_PER_STATE_CUBED
            + samples as f64 * states * EXACT_S_PER_SAMPLE_STATE;
        match most {
            0 | 1 => (exact, f64::INFINITY),
            _ => (exact, structured),
        }
    }

    /// The bound ρ of the rates \[1/s\] the series' steps are set by, before the coupling
    /// (`Crowd::refresh` adds it): the fastest mode or walker, and the largest damping rate of
    /// either.
    fn rate_estimate(&self, walkers: &[Walker]) -> f64 {
        let largest = |v: &mut dyn Iterator<Item = f64>| v.fold(0.0f64, f64::max);
        let d = &self.ops.modal_damping;
        let frequency = largest(&mut self.ops.omega.iter().copied())
            .max(largest(&mut walkers.iter().map(|w| w.pedestrian.omega_n())));
        let damping =
            largest(&mut d.row_iter().map(|r| r.iter().map(|x| x.abs()).sum())).max(largest(
                &mut walkers
                    .iter()
                    .map(|w| w.pedestrian.damping_n_s_per_m / w.pedestrian.mass_kg),
            ));
        frequency + damping
    }

    /// [`Solver::run_with_impulses`] by the structured integrator, from its checked inputs:
    /// the impulses' jumps, the channels and their buffers.
    pub(super) fn run_structured(
        &mut self,
        walkers: &[Walker],
        kicks: &mut Kicks,
        channels: Vec<Channel>,
        (samples, data): (usize, Vec<Vec<f64>>),
        end: f64,
    ) -> Result<Response, ModelError> {
        let fs = self.options.output.sample_rate_hz;
        let rate = self.rate_estimate(walkers);
        let events: usize = walkers.iter().map(|w| w.footfalls.len() + 1).sum();
        pbi_param::limits::STEPS.check(
            "solver.integrator",
            "structured",
            events as f64 + end * rate / STEP_THETA,
            &format!(
                "the series' steps are at most {STEP_THETA}/ρ long, and the fastest rate here is \
                 ρ = {rate:.3e} 1/s (the bridge's modes, a walker's √(k/m) or c/m): use the \
                 exact engine (`kind = \"exact\"`) or fewer modes"
            ),
        )?;
        let tracks = empty_tracks(walkers, fs);
        let (events, groups, mut sets) = event_groups(walkers);
        let ops = &self.ops;
        let k = ops.modes;
        let omega: Vec<f64> = ops.omega.iter().copied().collect();
        let damping = match &ops.diagonal_damping {
            Some(d) => ModalDamping::Diagonal(d.clone()),
            None => ModalDamping::Full(
                (0..k * k)
                    .map(|i| ops.modal_damping[(i / k, i % k)])
                    .collect(),
            ),
        };
        let mut crowd = Crowd {
            modes: k,
            omega: &omega,
            omega_squared: omega.iter().map(|w| w * w).collect(),
            damping,
            gravity_m_s2: self
                .options
                .output
                .include_weight
                .then_some(self.options.output.gravity_m_s2),
            contacts: Contacts {
                psi: vec![Vec::new(); k],
                ..Contacts::default()
            },
            scale: Vec::new(),
            rate_bound: 0.0,
        };
        crowd.refresh();
        let mut run = Run {
            crowd,
            outputs: Outputs::new(&channels, walkers.len()),
            response_psi: self.response_psi.as_slice(),
            points_psi: &self.points_psi,
            fs,
            x: vec![0.0; 2 * k],
            t: 0.0,
            next_sample: 0,
            data,
            tracks,
            work: Work::default(),
        };
        let mut records = Vec::new();
        let mut events_done = 0;
        for (g, group) in groups.iter().enumerate() {
            let te = events[group.start].0;
            run.to((te, samples_before(te, fs).min(samples)), kicks)?;
            let new_contacts = std::mem::take(&mut sets[g]);
            let before = self.options.record_events.then(|| {
                let c = &run.crowd.contacts;
                let contacts = c.walker.iter().copied().zip(c.position_m.iter().copied());
                (run.x.clone(), contacts.collect::<Vec<_>>())
            });
            self.transfer_crowd(&mut run, walkers, &new_contacts, &events[group.clone()])?;
            if let Some((before, contacts_before)) = before {
                records.push(EventRecord {
                    time_s: te,
                    before,
                    after: run.x.clone(),
                    contacts_before,
                    contacts_after: new_contacts,
                });
            }
            events_done += 1;
        }
        run.to((end, samples), kicks)?;
        let Run {
            data, tracks, work, ..
        } = run;
        self.stats.events = events_done;
        self.stats.series_steps = work.steps;
        let response = self.response(walkers, channels, (samples, data), tracks, records);
        response.check_finite()?;
        Ok(response)
    }

    /// The state after an event group, as [`Solver::transfer`] makes it: the bridge carried
    /// over, walkers that stay keep (w, ẇ) (adjusted for continuity when asked), walkers that
    /// enter start at w = 0 (or the static compression with weight) at rest, then each
    /// footfall applies the heel-strike rule; the contacts become `new_contacts`.
    fn transfer_crowd(
        &self,
        run: &mut Run<'_>,
        walkers: &[Walker],
        new_contacts: &[(usize, f64)],
        group: &[Event],
    ) -> Result<(), ModelError> {
        let k = self.ops.modes;
        let old = std::mem::take(&mut run.crowd.contacts);
        let x = &run.x;
        let mut next = Contacts {
            psi: vec![Vec::with_capacity(new_contacts.len()); k],
            ..Contacts::default()
        };
        let mut state = Vec::with_capacity(2 * k + 2 * new_contacts.len());
        state.extend_from_slice(&x[..2 * k]);
        // The old places of the walkers, found by walking both lists in walker order.
        let mut o = 0;
        let mut psi = vec![0.0; k];
        for &(w, position_m) in new_contacts {
            while o < old.len() && old.walker[o] < w {
                o += 1;
            }
            let stays = o < old.len() && old.walker[o] == w;
            let walker = &walkers[w];
            if stays && old.position_m[o] == position_m {
                psi.iter_mut().zip(old.psi_of(o)).for_each(|(a, b)| *a = b);
            } else {
                psi.copy_from_slice(self.participation_at(position_m)?.as_slice());
            }
            let (mut body, mut velocity) = match stays {
                true => (x[2 * k + 2 * o], x[2 * k + 2 * o + 1]),
                false => self.entry_state(walker),
            };
            if stays && self.options.continuous_body_motion {
                for (j, (new, was)) in psi.iter().zip(old.psi_of(o)).enumerate() {
                    body += (was - new) * x[j];
                    velocity += (was - new) * x[k + j];
                }
            }
            if let Some(kick) = heel_strike(group, w) {
                velocity = walker.rule.apply(velocity, kick);
            }
            state.extend([body, velocity]);
            let ped = &walker.pedestrian;
            next.walker.push(w);
            next.position_m.push(position_m);
            for (column, s) in next.psi.iter_mut().zip(&psi) {
                column.push(*s);
            }
            next.stiffness.push(ped.stiffness_n_per_m);
            next.damping.push(ped.damping_n_s_per_m);
            next.inverse_mass.push(1.0 / ped.mass_kg);
            next.omega.push(ped.omega_n());
        }
        run.crowd.contacts = next;
        run.crowd.refresh();
        run.x = state;
        Ok(())
    }
}
