//! # pbi-lateral
//!
//! Lateral pedestrian-bridge interaction: walkers balancing as inverted pendulums
//! ([`biodyn::lateral`], Macdonald 2009) coupled two-way to a bridge's lateral modes, with
//! every walker's footfall an event and the coupled system propagated exactly between events.
//!
//! **Equations.** In the bridge's modal coordinates `q` (mass-normalised, `Ω_b` the modes'
//! circular frequencies, `D` the modal damping matrix, with dampers and occupants the bridge's
//! own DOFs), walker `i` standing on the deck at `x_i` (its row `ψ_i = Φᵀ r(x_i)`, the deck's
//! lateral displacement there `ψ_iᵀ q`) with its centre of mass at the absolute lateral position
//! `Y_i` and its foot's centre of pressure at `u_i` relative to the deck:
//!
//! ```text
//! q̈ + D q̇ + Ω_b² q = Σᵢ ψᵢ Hᵢ,      Hᵢ = mᵢ Ωᵢ² (uᵢ + ψᵢᵀ q − Yᵢ)
//! Ÿᵢ = Ωᵢ² (Yᵢ − uᵢ − ψᵢᵀ q)                                        (Macdonald Eq. 2.2)
//! ```
//!
//! `Ωᵢ = √(g/Lᵢ)`. Between two events (any walker's footfall, entry or exit) `uᵢ` and `ψᵢ` are
//! constant and the system is linear and time-invariant. At a walker's footfall its foot moves
//! (`ψᵢ` to the new position), its centre of mass keeps its absolute state, and the new foot is
//! placed by Hof's law (`biodyn::lateral::LateralPedestrian::foot_position_m`).
//!
//! **Exact propagation, in a size that does not grow with the crowd.** Each walker follows
//! in closed form, `Yᵢ = uᵢ + (Yᵢ₀ − uᵢ) cosh Ω_g t + (Ẏᵢ₀/Ω_g) sinh Ω_g t + ψᵢᵀ w_g(t)`,
//! with `w_g` the response of `ẅ = Ω_g² (w − q)` from rest, shared by the walkers of one
//! pendulum frequency `Ω_g` (a group). Summed over the group, with `P_g = Σ mᵢ ψᵢ ψᵢᵀ`, the
//! deck's load is `Σ_g Ω_g² (P_g (q − w_g) − a_g e^{Ω_g t} − b_g e^{−Ω_g t})`, where
//! `a_g, b_g = ½ Σ mᵢ ψᵢ ((Yᵢ₀ − uᵢ) ± Ẏᵢ₀/Ω_g)` are fixed at the interval's start. So
//! `(q, q̇, w_g, ẇ_g, e^{±Ω_g t})` is a closed linear system, and each interval is one matrix
//! exponential of size `2n + (2n + 2)·groups` (n modes), whatever the number of walkers, and
//! O(walkers × n²) at each event to sum the groups afresh.
//!
//! **The pitfall of the unstable pendulum** (`../shared/research-lateral.md` §7): every walker
//! has an eigenvalue `+Ω_g` that only its own foot placement controls. No sum over walkers is
//! therefore carried from one interval to the next: `P_g`, `a_g` and `b_g` are summed afresh
//! from the walkers' own states at the start of every interval, and each walker's state is corrected by
//! its own foot placement at each of its footfalls, so round-off cannot grow as `e^{Ω t}`.

mod interval;
pub mod onset;
pub mod stability;

use biodyn::lateral::{Foot, LateralPedestrian, steady_gait};
use fe_beam::Bridge;
use interval::{Group, Interval};
use nalgebra::{DMatrix, DVector};
use pbi_types::{
    BridgeOperators, Channel, ModelError, OutputOptions, ParameterError, Response, Simulate,
    SolveStats, Track, Walker, record_buffers, samples_before,
};
use std::ops::ControlFlow;

/// What the lateral model reads besides the output options.
#[derive(Debug, Clone, PartialEq)]
pub struct LateralOptions {
    /// The output grid, response points, channels and gravity (`include_weight` has no
    /// meaning laterally and is not read).
    pub output: OutputOptions,
    /// The walkers' body (every walker's, unless [`LateralSolver::simulate_bodies`] is given
    /// one per walker).
    pub body: LateralPedestrian,
    /// Lateral modes kept (all when `None`).
    pub modes: Option<usize>,
}

impl Default for LateralOptions {
    fn default() -> LateralOptions {
        LateralOptions {
            output: OutputOptions::default(),
            body: LateralPedestrian::MACDONALD_2009,
            modes: None,
        }
    }
}

/// The lateral model on one bridge, whose modes are its lateral modes.
#[derive(Debug, Clone)]
pub struct LateralSolver {
    operators: BridgeOperators,
    bridge: Bridge,
    options: LateralOptions,
    response_position_m: f64,
}

impl LateralSolver {
    /// The model on `bridge` (its modes read as lateral modes: a modal bridge of lateral modes,
    /// a beam of lateral bending stiffness).
    pub fn new(bridge: &Bridge, options: LateralOptions) -> Result<LateralSolver, ModelError> {
        options.output.check()?;
        options.body.validate().map_err(|e| e.within("body"))?;
        let operators = BridgeOperators::new(bridge, options.modes)?;
        let response_position_m = options
            .output
            .check_positions(bridge.line.deck_length_m(), bridge.midspan_m())?;
        Ok(LateralSolver {
            operators,
            bridge: bridge.clone(),
            options,
            response_position_m,
        })
    }

    /// The modal row `ψ = Φᵀ r(x)` of a deck position.
    fn row(&self, x_m: f64) -> Result<DVector<f64>, ModelError> {
        let r = self.bridge.interpolation_row(x_m)?;
        Ok(self.operators.participation(&DVector::from_vec(r)))
    }

    /// The crossing of `walkers` (their footfalls, exits and pace from the vertical gait; the
    /// lateral gait frequency is half the pace), each with its own lateral body
    /// (`bodies[i]`).
    pub fn simulate_bodies(
        &self,
        walkers: &[Walker],
        bodies: &[LateralPedestrian],
    ) -> Result<Response, ModelError> {
        let out = &self.options.output;
        let fs = out.sample_rate_hz;
        let last_exit = walkers.iter().map(|w| w.exit_time_s).fold(0.0, f64::max);
        let end_s = last_exit + out.free_vibration_s;
        let channels = out.channels(walkers.len(), true);
        let (samples, mut data) = record_buffers(end_s, fs, channels.len())?;
        let points: Vec<DVector<f64>> = out
            .response_positions_m
            .iter()
            .map(|&x| self.row(x))
            .collect::<Result<_, _>>()?;
        let response_row = self.row(self.response_position_m)?;
        let mut tracks = vec![Track::default(); walkers.len()];
        let recorder = Recorder {
            channels: &channels,
            response_row: &response_row,
            points: &points,
        };
        let at_rest = DVector::zeros(self.operators.modes);
        let stats = self.propagate(walkers, bodies, &at_rest, samples, |moment| {
            recorder.record(&moment, &mut data);
            for &i in moment.on_deck {
                let x = walkers[i].footfalls[moment.states[i].next_footfall - 1].position_m;
                tracks[i].set(moment.sample, x);
            }
            ControlFlow::Continue(())
        })?;
        let response = Response {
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
            response_positions_m: out.response_positions_m.clone(),
            events: Vec::new(),
            stats,
        };
        response.check_finite()?;
        Ok(response)
    }

    /// The deck's energy `Σ q̇² + ω² q²` (mass-normalised modal coordinates, attachment DOFs
    /// included) at up to `samples` samples of the output rate, the deck released at t = 0
    /// with the modal velocities `modal_velocity` (one per kept mode and attachment DOF) under
    /// `walkers` with their `bodies`. The record stops early, at the first sample whose energy
    /// leaves `[1e-24, 1e150]` times the first's: whether it grows or decays is known by then,
    /// and a decay is stopped while its amplitude (1e-12 of the first) is far above the
    /// round-off of the walkers' own states, which would hold it on a floor.
    pub fn free_energy(
        &self,
        walkers: &[Walker],
        bodies: &[LateralPedestrian],
        modal_velocity: &[f64],
        samples: usize,
    ) -> Result<Vec<f64>, ModelError> {
        let n = self.operators.modes;
        if modal_velocity.len() != n {
            return Err(ParameterError::new(
                "modal_velocity",
                modal_velocity.len(),
                format!("give one per kept mode and attachment DOF ({n})"),
            )
            .into());
        }
        for (i, v) in modal_velocity.iter().enumerate() {
            pbi_param::finite(format!("modal_velocity[{i}]"), *v)?;
        }
        let omega = &self.operators.omega;
        let mut energy = Vec::with_capacity(samples.min(1 << 20));
        self.propagate(
            walkers,
            bodies,
            &DVector::from_column_slice(modal_velocity),
            samples,
            |moment| {
                let (q, qd) = (moment.interval.q(moment.z), moment.interval.qd(moment.z));
                let e: f64 = (0..n)
                    .map(|k| qd[k] * qd[k] + (omega[k] * q[k]).powi(2))
                    .sum();
                let first = energy.first().copied().unwrap_or(e);
                energy.push(e);
                let ratio = e / first;
                if !(1e-24..=1e150).contains(&ratio) {
                    ControlFlow::Break(())
                } else {
                    ControlFlow::Continue(())
                }
            },
        )?;
        Ok(energy)
    }

    /// Propagates the deck from rest at t = 0 with the modal velocities `qd0`, and every
    /// walker through its footfalls, calling `visit` at each of the `samples` samples until it
    /// breaks.
    fn propagate(
        &self,
        walkers: &[Walker],
        bodies: &[LateralPedestrian],
        qd0: &DVector<f64>,
        samples: usize,
        mut visit: impl FnMut(Moment<'_>) -> ControlFlow<()>,
    ) -> Result<SolveStats, ModelError> {
        pbi_types::require_walkers(walkers)?;
        if bodies.len() != walkers.len() {
            return Err(ParameterError::new(
                "bodies",
                bodies.len(),
                format!("give one lateral body per walker ({})", walkers.len()),
            )
            .into());
        }
        let g = self.options.output.gravity_m_s2;
        let n = self.operators.modes;
        let mut states = Vec::with_capacity(walkers.len());
        let mut groups: Vec<f64> = Vec::new();
        for (i, (w, body)) in walkers.iter().zip(bodies).enumerate() {
            w.validate(i)?;
            body.validate()
                .map_err(|e| e.within(format!("walkers[{i}].lateral")))?;
            let omega = body.omega_rad_s(g);
            let group = match groups.iter().position(|&o| o.to_bits() == omega.to_bits()) {
                Some(k) => k,
                None => {
                    groups.push(omega);
                    groups.len() - 1
                }
            };
            // The steady rigid-floor gait at the lateral gait frequency: the CoM's speed
            // towards the first (right) foot as the walker steps on.
            let gait = steady_gait(body, 0.5 * w.pace_frequency_hz, g)
                .map_err(|e| ModelError::from(e.within(format!("walkers[{i}]"))))?;
            states.push(WalkerState {
                body: *body,
                mass_kg: body.mass_kg,
                omega,
                group,
                entry_speed_m_per_s: gait.footfall_speed_m_per_s,
                on_deck: false,
                foot: Foot::Left,
                next_footfall: 0,
                row: DVector::zeros(n),
                cop_m: 0.0,
                com_m: 0.0,
                com_m_per_s: 0.0,
            });
        }
        let events = Events::of(walkers);
        let fs = self.options.output.sample_rate_hz;
        let mut q = DVector::zeros(n);
        let mut qd = qd0.clone();
        let mut t = 0.0;
        let mut sample = 0usize;
        let mut stats = SolveStats::default();
        let mut k = 0;
        loop {
            let next = events.times.get(k).map(|e| e.0);
            // Propagate from t to the next event, visiting the samples in [t, next) (all the
            // rest after the last event).
            let on_deck: Vec<usize> = (0..states.len()).filter(|&i| states[i].on_deck).collect();
            let interval =
                Interval::new(&self.operators, &groups_of(&states, &on_deck, &groups, n))?;
            let upto = next.map_or(samples, |te| samples_before(te, fs).min(samples));
            let mut z = interval.start(&q, &qd);
            let mut at = t;
            while sample < upto {
                let ts = sample as f64 / fs;
                z = interval.advance(&z, ts - at);
                at = ts;
                let flow = visit(Moment {
                    sample,
                    elapsed_s: ts - t,
                    interval: &interval,
                    z: &z,
                    states: &states,
                    on_deck: &on_deck,
                });
                sample += 1;
                if flow.is_break() {
                    return Ok(stats);
                }
            }
            let Some(te) = next else { break };
            z = interval.advance(&z, te - at);
            q = interval.q(&z).into_owned();
            qd = interval.qd(&z).into_owned();
            for &i in &on_deck {
                let (y, v) = states[i].com_at(&interval, &z, te - t);
                states[i].com_m = y;
                states[i].com_m_per_s = v;
            }
            t = te;
            // Every event at this instant.
            stats.events += 1;
            while let Some(&(_, i, kind)) = events.times.get(k).filter(|e| e.0 == t) {
                match kind {
                    EventKind::Footfall => {
                        let x = walkers[i].footfalls[states[i].next_footfall].position_m;
                        let row = self.row(x)?;
                        states[i].step_on(row, &q, &qd);
                    }
                    EventKind::Exit => states[i].on_deck = false,
                }
                k += 1;
            }
        }
        Ok(stats)
    }
}

/// The state at one sample: the interval it falls in, the coupled state `z` there,
/// `elapsed_s` after the interval's start, and the walkers (as at the interval's start).
struct Moment<'a> {
    sample: usize,
    elapsed_s: f64,
    interval: &'a Interval,
    z: &'a DVector<f64>,
    states: &'a [WalkerState],
    on_deck: &'a [usize],
}

impl Moment<'_> {
    /// Walker i's force on the deck [N] and its centre of mass's acceleration [m/s²] (`None`
    /// off the deck).
    fn walker(&self, i: usize) -> Option<(f64, f64)> {
        let s = &self.states[i];
        s.on_deck.then(|| {
            let (y, _) = s.com_at(self.interval, self.z, self.elapsed_s);
            let force =
                s.mass_kg * s.omega * s.omega * (s.cop_m + s.row.dot(&self.interval.q(self.z)) - y);
            (force, -force / s.mass_kg)
        })
    }
}

impl Simulate for LateralSolver {
    fn model(&self) -> &'static str {
        "lateral"
    }

    /// Every walker with the options' body.
    fn simulate(&mut self, walkers: &[Walker]) -> Result<Response, ModelError> {
        let bodies = vec![self.options.body; walkers.len()];
        self.simulate_bodies(walkers, &bodies)
    }
}

/// A walker's lateral state: its foot, the row of the deck under it, its centre of pressure
/// relative to the deck and its centre of mass's absolute position and velocity (at the start
/// of the current interval).
#[derive(Debug, Clone)]
struct WalkerState {
    body: LateralPedestrian,
    mass_kg: f64,
    omega: f64,
    group: usize,
    entry_speed_m_per_s: f64,
    on_deck: bool,
    foot: Foot,
    next_footfall: usize,
    row: DVector<f64>,
    cop_m: f64,
    com_m: f64,
    com_m_per_s: f64,
}

impl WalkerState {
    /// The centre of mass's absolute position and velocity `elapsed_s` into the interval.
    fn com_at(&self, interval: &Interval, z: &DVector<f64>, elapsed_s: f64) -> (f64, f64) {
        let o = self.omega;
        let (c, s) = ((o * elapsed_s).cosh(), (o * elapsed_s).sinh());
        let (w, wd) = interval.filters(z, self.group);
        let d = self.com_m - self.cop_m;
        (
            self.cop_m + d * c + self.com_m_per_s * s / o + self.row.dot(&w),
            d * o * s + self.com_m_per_s * c + self.row.dot(&wd),
        )
    }

    /// A footfall at the position of `row`: the foot changes, the centre of mass keeps its
    /// absolute state (or enters in its steady gait), the new foot is placed by Hof's law.
    fn step_on(&mut self, row: DVector<f64>, q: &DVector<f64>, qd: &DVector<f64>) {
        let deck = row.dot(q);
        let deck_velocity = row.dot(qd);
        if !self.on_deck {
            self.on_deck = true;
            self.foot = Foot::Right;
            self.com_m = deck;
            self.com_m_per_s = deck_velocity + self.entry_speed_m_per_s;
        } else {
            self.foot = self.foot.other();
        }
        self.row = row;
        self.next_footfall += 1;
        self.cop_m = self.body.foot_position_m(
            self.foot,
            self.com_m - deck,
            self.com_m_per_s - deck_velocity,
            deck_velocity,
            self.omega,
        );
    }
}

/// The walkers on the deck summed by group: `P_g`, and the free part of their centres of
/// mass, `Σ mᵢ ψᵢ (Yᵢ − uᵢ)` and `Σ mᵢ ψᵢ Ẏᵢ`, summed afresh from the walkers' own states at
/// every interval (never carried: see the crate's docs on the unstable pendulum).
fn groups_of(states: &[WalkerState], on_deck: &[usize], omegas: &[f64], n: usize) -> Vec<Group> {
    let mut groups: Vec<Group> = omegas
        .iter()
        .map(|&omega| Group {
            omega,
            walkers: 0,
            stiffness: DMatrix::zeros(n, n),
            offset: DVector::zeros(n),
            rate: DVector::zeros(n),
        })
        .collect();
    for &i in on_deck {
        let s = &states[i];
        let g = &mut groups[s.group];
        g.walkers += 1;
        g.stiffness.ger(s.mass_kg, &s.row, &s.row, 1.0);
        g.offset.axpy(s.mass_kg * (s.com_m - s.cop_m), &s.row, 1.0);
        g.rate.axpy(s.mass_kg * s.com_m_per_s, &s.row, 1.0);
    }
    groups
}

#[derive(Debug, Clone, Copy, PartialEq)]
enum EventKind {
    Footfall,
    Exit,
}

/// Every walker's footfalls and exit, in time order (walkers in order at one instant).
struct Events {
    times: Vec<(f64, usize, EventKind)>,
}

impl Events {
    fn of(walkers: &[Walker]) -> Events {
        let mut times: Vec<(f64, usize, EventKind)> = walkers
            .iter()
            .enumerate()
            .flat_map(|(i, w)| {
                w.footfalls
                    .iter()
                    .map(move |f| (f.time_s, i, EventKind::Footfall))
                    .chain(std::iter::once((w.exit_time_s, i, EventKind::Exit)))
            })
            .collect();
        // Exits before footfalls at one instant, then by walker: a stable order.
        times.sort_by(|a, b| {
            a.0.total_cmp(&b.0)
                .then((a.2 == EventKind::Footfall).cmp(&(b.2 == EventKind::Footfall)))
                .then(a.1.cmp(&b.1))
        });
        Events { times }
    }
}

/// Writes the channels of one sample.
struct Recorder<'a> {
    channels: &'a [Channel],
    response_row: &'a DVector<f64>,
    points: &'a [DVector<f64>],
}

impl Recorder<'_> {
    fn record(&self, moment: &Moment<'_>, data: &mut [Vec<f64>]) {
        let (interval, z) = (moment.interval, moment.z);
        let (q, qd) = (interval.q(z), interval.qd(z));
        let qdd = interval.qdd(z);
        for (c, out) in self.channels.iter().zip(data.iter_mut()) {
            out[moment.sample] = match *c {
                Channel::ResponseDisplacement => self.response_row.dot(&q),
                Channel::ResponseVelocity => self.response_row.dot(&qd),
                Channel::ResponseAccel => self.response_row.dot(&qdd),
                Channel::PointDisplacement(p) => self.points[p].dot(&q),
                Channel::PointVelocity(p) => self.points[p].dot(&qd),
                Channel::PointAccel(p) => self.points[p].dot(&qdd),
                Channel::ContactForce(i) => moment.walker(i).map_or(0.0, |w| w.0),
                Channel::BodyAccel(i) => moment.walker(i).map_or(f64::NAN, |w| w.1),
            };
        }
    }
}
