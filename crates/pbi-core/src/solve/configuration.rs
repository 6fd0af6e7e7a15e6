//! The configurations of a run: each contact configuration's engine (its decomposition or
//! stepping scheme) and projections, built ahead in chains, carried over or taken from the
//! cache.

use super::cache::{BYTES_PER_STATE_SQUARED, Lineage};
use super::{Integrator, Solver};
use crate::exact::{Dense, Modal};
use crate::propagate::{AboutEquilibrium, Propagate};
use crate::secular::{self, WalkerCoupling};
use crate::stepping::{Newmark, Rk4, rk4_stability_limit};
use crate::system::{Contact, CoupledSystem};
use nalgebra::{Complex, DVector};
use pbi_types::{Channel, ModelError, Walker};
use rayon::prelude::*;
use std::collections::HashMap;
use std::sync::Arc;

pub(super) enum Engine {
    /// The exact modal form: samples of every channel written in place.
    Modal { modal: Modal, mu: Vec<Complex<f64>> },
    /// Any other integrator, sample by sample.
    Stepped(Box<dyn Propagate>),
}

pub(super) struct Configuration {
    /// Unique within its solver: what a configuration carried over from this one names as its
    /// parent ([`Lineage`]).
    pub(super) id: u64,
    pub(super) system: CoupledSystem,
    pub(super) equilibrium: DVector<f64>,
    pub(super) engine: Engine,
    /// Every channel this configuration can output, projected once.
    pub(super) projections: HashMap<Channel, Projection>,
    /// Estimated memory [bytes].
    pub(super) bytes: usize,
}

/// A channel of one configuration: `value = row · x̃ + constant` with `x̃ = x − x_eq`, and in
/// modal coordinates `Σ Re(weightsⱼ qⱼ) + constant`.
pub(super) struct Projection {
    pub(super) row: DVector<f64>,
    pub(super) constant: f64,
    pub(super) weights: Vec<Complex<f64>>,
}

impl Configuration {
    /// A configuration with the projections of `channels` (those it can output).
    pub(super) fn new(
        system: CoupledSystem,
        equilibrium: DVector<f64>,
        engine: Engine,
        walkers: &[Walker],
        channels: &[Channel],
    ) -> Self {
        let states = system.size();
        let mut config = Configuration {
            id: 0,
            system,
            equilibrium,
            engine,
            projections: HashMap::new(),
            bytes: BYTES_PER_STATE_SQUARED * states * states,
        };
        config.projections = channels
            .iter()
            .filter_map(|&ch| Some((ch, config.project(ch, walkers)?)))
            .collect();
        config
    }

    /// The projection of a channel; `None` when its walker is not on the deck.
    pub(super) fn project(&self, channel: Channel, walkers: &[Walker]) -> Option<Projection> {
        let (row, d) = self.system.channel_row(channel, walkers)?;
        let weights = match &self.engine {
            // An acceleration `r A x̃` is `Σ Re((rV)ⱼ λⱼ qⱼ)` (A V = V Λ): from the few states
            // r picks instead of the dense row, as a displacement or force is.
            Engine::Modal { modal, .. } => match self.system.rate_row(channel) {
                Some(r) => modal.rate_weights(&r),
                None => modal.output_weights(&row),
            },
            _ => Vec::new(),
        };
        Some(Projection {
            constant: row.dot(&self.equilibrium) + d,
            row,
            weights,
        })
    }
}

/// A configuration just built, with what its counters need.
pub(super) struct Built {
    pub(super) configuration: Configuration,
    pub(super) secular: bool,
    pub(super) updated: bool,
    pub(super) dense_fallback: bool,
    pub(super) residual: f64,
}

/// Event groups whose configurations are built together, in parallel, ahead of propagation.
pub(super) const PREBUILD_WINDOW: usize = 64;

/// Configurations built in one chain (a contiguous run of the window, on one thread), each
/// carried over from the one before it where a single walker moved, entered or left: the
/// window's first chain continues from the configuration the run is in, each later one starts
/// with a fresh decomposition ([`starts_chain`]). The chains are cut by the event group's
/// place in the run alone, whatever the number of threads and whatever the cache holds, so
/// that the response depends on neither.
pub(super) const CHAIN: usize = 32;

/// Whether the configuration after event group `g` is decomposed afresh rather than carried
/// over from the one before it.
pub(super) fn starts_chain(g: usize) -> bool {
    g.is_multiple_of(CHAIN) && !g.is_multiple_of(PREBUILD_WINDOW)
}

impl Solver {
    /// The configuration of these contacts carried over from `parent` (afresh without one),
    /// from the cache, from those built ahead, or built now with the projections of
    /// `channels`.
    pub(super) fn configuration(
        &mut self,
        walkers: &[Walker],
        contacts: &[(usize, f64)],
        channels: &[Channel],
        parent: Option<&Arc<Configuration>>,
    ) -> Result<Arc<Configuration>, ModelError> {
        let lineage = Lineage::of(walkers, contacts, parent.map(|p| &**p));
        if let Some(c) = self.cache.get_mut(&lineage) {
            c.last_run = self.runs;
            return Ok(c.configuration.clone());
        }
        let configuration = match self.ahead.remove(&lineage) {
            Some(c) => c,
            None => {
                let built = self.build(walkers, contacts, channels, parent.map(|p| &**p))?;
                self.adopt(built)
            }
        };
        self.offer(lineage, &configuration);
        Ok(configuration)
    }

    /// A configuration just built, counted and given its id.
    pub(super) fn adopt(&mut self, built: Built) -> Arc<Configuration> {
        self.count(&built);
        let mut configuration = built.configuration;
        configuration.id = self.next_id;
        self.next_id += 1;
        Arc::new(configuration)
    }

    /// A configuration the cache or the configurations built ahead hold under this lineage.
    pub(super) fn known(&self, lineage: &Lineage) -> Option<Arc<Configuration>> {
        match self.cache.get(lineage) {
            Some(c) => Some(c.configuration.clone()),
            None => self.ahead.get(lineage).cloned(),
        }
    }

    /// Builds, in parallel, the configurations after the event groups `first..` whose contacts
    /// are `sets` and that neither the cache nor earlier builds hold under the lineage the run
    /// will ask for (from `current`, the configuration the run is in, on along the window, each
    /// carried over from the one before unless [`starts_chain`]). Each run of consecutive
    /// missing configurations is a chain built on one thread, in order.
    pub(super) fn prebuild(
        &mut self,
        walkers: &[Walker],
        sets: &[Vec<(usize, f64)>],
        first: usize,
        channels: &[Channel],
        current: &Arc<Configuration>,
    ) -> Result<(), ModelError> {
        // A chain: the configuration its first is carried over from (None: afresh), then its
        // sets, each carried over from the one before.
        type Chain<'s> = (Option<Arc<Configuration>>, Vec<&'s [(usize, f64)]>);
        let mut chains: Vec<Chain> = Vec::new();
        // The configuration before the next set when it is known; None once it is to be built.
        let mut before = Some(current.clone());
        let mut building = false;
        for (i, set) in sets.iter().enumerate() {
            let fresh = starts_chain(first + i);
            if building && !fresh {
                chains.last_mut().expect("a chain is open").1.push(set);
                continue;
            }
            let parent = if fresh { None } else { before.clone() };
            let lineage = Lineage::of(walkers, set, parent.as_deref());
            match self.known(&lineage) {
                Some(c) => {
                    before = Some(c);
                    building = false;
                }
                None => {
                    chains.push((parent, vec![set]));
                    before = None;
                    building = true;
                }
            }
        }
        if chains.iter().map(|c| c.1.len()).sum::<usize>() < 2 {
            return Ok(());
        }
        let this = &*self;
        let built: Vec<Result<Vec<Built>, ModelError>> = chains
            .par_iter()
            .map(|(parent, chain)| {
                let mut out: Vec<Built> = Vec::with_capacity(chain.len());
                for set in chain {
                    let previous = match out.last() {
                        Some(b) => Some(&b.configuration),
                        None => parent.as_deref(),
                    };
                    out.push(this.build(walkers, set, channels, previous)?);
                }
                Ok(out)
            })
            .collect();
        for ((parent, chain), chain_built) in chains.iter().zip(built) {
            let mut parent = parent.clone();
            for (set, b) in chain.iter().zip(chain_built?) {
                let lineage = Lineage::of(walkers, set, parent.as_deref());
                let configuration = self.adopt(b);
                self.ahead.insert(lineage, configuration.clone());
                parent = Some(configuration);
            }
        }
        Ok(())
    }

    /// Counts a built configuration.
    pub(super) fn count(&mut self, built: &Built) {
        self.stats.configurations += 1;
        self.stats.secular_decompositions += usize::from(built.secular);
        self.stats.updated_decompositions += usize::from(built.updated);
        self.stats.dense_fallbacks += usize::from(built.dense_fallback);
        self.stats.eigen_residual = self.stats.eigen_residual.max(built.residual);
    }

    /// Builds the configuration of these contacts (no cache, no counters: callable from
    /// several threads). With `previous`, the configuration just before, whose decomposition
    /// is carried over when one contact moved between them.
    pub(super) fn build(
        &self,
        walkers: &[Walker],
        contacts: &[(usize, f64)],
        channels: &[Channel],
        previous: Option<&Configuration>,
    ) -> Result<Built, ModelError> {
        let system = self.system(walkers, contacts)?;
        let equilibrium = system.equilibrium()?;
        let dt = self.step_s();
        let (mut secular, mut updated, mut dense_fallback, mut residual) =
            (false, false, false, 0.0);
        let engine = match &self.options.integrator {
            // (`auto` builds configurations when it chose the exact engine.)
            Integrator::Exact | Integrator::Auto => {
                let modal = match self.secular(&system, walkers) {
                    Some(m) => {
                        secular = true;
                        Some(m)
                    }
                    None => match carried_over(previous, &system, walkers, |set| {
                        self.system(walkers, set).ok()
                    }) {
                        Some(m) => {
                            updated = true;
                            Some(m)
                        }
                        None => Modal::new(&system.a, &system.state_scale),
                    },
                };
                match modal {
                    Some(modal) => {
                        residual = modal.residual;
                        let mu = modal.lambda.iter().map(|l| (l * dt).exp()).collect();
                        Engine::Modal { modal, mu }
                    }
                    None => {
                        dense_fallback = true;
                        Engine::Stepped(Box::new(Dense::new(&system.a, &system.state_scale, dt)))
                    }
                }
            }
            // (The structured integrator runs without configurations, `structured`.)
            Integrator::ExactDense | Integrator::Structured => {
                Engine::Stepped(Box::new(Dense::new(&system.a, &system.state_scale, dt)))
            }
            Integrator::Newmark {
                beta,
                gamma,
                time_step_s,
            } => Engine::Stepped(Box::new(AboutEquilibrium {
                engine: Newmark::new(&system, *beta, *gamma, substep(dt, *time_step_s))?,
                equilibrium: equilibrium.clone(),
            })),
            Integrator::Rk4 { time_step_s } => {
                let h = substep(dt, *time_step_s);
                let eig = system.scaled_a().complex_eigenvalues();
                let eig: Vec<Complex<f64>> = eig.iter().copied().collect();
                let limit = rk4_stability_limit(&eig);
                if h > limit {
                    let fastest = eig.iter().fold(0.0f64, |m, l| m.max(l.norm()));
                    return Err(ModelError::UnstableTimeStep {
                        time_step_s: h,
                        limit_s: limit,
                        fastest_hz: fastest / (2.0 * std::f64::consts::PI),
                    });
                }
                Engine::Stepped(Box::new(AboutEquilibrium {
                    engine: Rk4::new(&system, h),
                    equilibrium: equilibrium.clone(),
                }))
            }
            Integrator::Custom(integrate) => Engine::Stepped(integrate.propagator(&system, dt)?),
        };
        Ok(Built {
            configuration: Configuration::new(system, equilibrium, engine, walkers, channels),
            secular,
            updated,
            dense_fallback,
            residual,
        })
    }

    /// The decomposition by the secular equation, where it applies (diagonal modal damping, at
    /// most one walker on the deck) and passes its checks.
    pub(super) fn secular(&self, system: &CoupledSystem, walkers: &[Walker]) -> Option<Modal> {
        let damping = self.ops.diagonal_damping.as_ref()?;
        let coupling = match system.contacts.as_slice() {
            [] => None,
            [contact] => {
                let p = &walkers[contact.walker].pedestrian;
                Some(WalkerCoupling {
                    psi: contact.psi.as_slice(),
                    mass_kg: p.mass_kg,
                    damping_n_s_per_m: p.damping_n_s_per_m,
                    stiffness_n_per_m: p.stiffness_n_per_m,
                })
            }
            _ => return None,
        };
        secular::decompose(
            self.ops.omega.as_slice(),
            damping,
            coupling,
            &system.state_scale,
        )
    }
}

/// Most walkers changing at one instant whose configuration is carried over, one walker at
/// a time. The updates of one chain run in sequence while fresh decompositions are built in
/// parallel: 100 identical walkers at 2 Hz, 1 s apart (every walker on the deck steps at
/// once, about 12), took 0.28 s carried in up to 16 steps against 0.10–0.13 s afresh; with 4,
/// 0.12 s (`benches/examples/identical.rs`, 2 threads).
const MOST_CHANGES_CARRIED: usize = 4;

/// The decomposition of `system` carried over from the configuration before it, when that
/// one has a modal decomposition: one walker at a time, its contact moved (a rank-two update),
/// it entered (its decoupled states added, then coupled by an update) or it left (decoupled by
/// an update, then its states removed). When several walkers changed at one instant (footfalls
/// that coincide, an entry at another's footfall), through the configurations between, each
/// walker's change in walker order, their systems built by `system_of`.
fn carried_over(
    previous: Option<&Configuration>,
    system: &CoupledSystem,
    walkers: &[Walker],
    system_of: impl Fn(&[(usize, f64)]) -> Option<CoupledSystem>,
) -> Option<Modal> {
    let previous = previous?;
    let Engine::Modal { modal, .. } = &previous.engine else {
        return None;
    };
    let steps = steps_between(&previous.system.contacts, &system.contacts)?;
    let Some((_, between)) = steps.split_last() else {
        return carried_one(modal, &previous.system, system, walkers);
    };
    let mut from = system_of(&between[0])?;
    let mut carried = carried_one(modal, &previous.system, &from, walkers)?;
    for set in &between[1..] {
        let to = system_of(set)?;
        carried = carried_one(&carried, &from, &to, walkers)?;
        from = to;
    }
    carried_one(&carried, &from, system, walkers)
}

/// The contact sets from `old` to `new` one walker's change at a time, in walker order, the
/// last being `new`'s: empty when at most one walker changed, `None` above
/// [`MOST_CHANGES_CARRIED`].
fn steps_between(old: &[Contact], new: &[Contact]) -> Option<Vec<Vec<(usize, f64)>>> {
    let position = |contacts: &[Contact], w: usize| {
        contacts
            .iter()
            .find(|c| c.walker == w)
            .map(|c| c.position_m.to_bits())
    };
    let mut changed: Vec<usize> = old
        .iter()
        .chain(new)
        .map(|c| c.walker)
        .filter(|&w| position(old, w) != position(new, w))
        .collect();
    changed.sort_unstable();
    changed.dedup();
    if changed.len() <= 1 {
        return Some(Vec::new());
    }
    if changed.len() > MOST_CHANGES_CARRIED {
        return None;
    }
    let mut set: Vec<(usize, f64)> = old.iter().map(|c| (c.walker, c.position_m)).collect();
    let mut steps = Vec::with_capacity(changed.len());
    for w in changed {
        set.retain(|c| c.0 != w);
        if let Some(c) = new.iter().find(|c| c.walker == w) {
            set.push((w, c.position_m));
            set.sort_by_key(|c| c.0);
        }
        steps.push(set.clone());
    }
    Some(steps)
}

/// The decomposition of `system` carried over from `modal`, that of `old`, when they differ by
/// one walker (see [`carried_over`]).
fn carried_one(
    modal: &Modal,
    old: &CoupledSystem,
    system: &CoupledSystem,
    walkers: &[Walker],
) -> Option<Modal> {
    let scale = &system.state_scale;
    // The place of the one walker in `more` that `fewer` lacks, all others alike.
    let extra = |more: &CoupledSystem, fewer: &CoupledSystem| -> Option<usize> {
        let p = (0..more.contacts.len()).find(|&p| {
            fewer
                .contacts
                .get(p)
                .is_none_or(|c| c.walker != more.contacts[p].walker)
        })?;
        let others = more
            .contacts
            .iter()
            .enumerate()
            .filter(|&(q, _)| q != p)
            .map(|(_, c)| c);
        others
            .zip(&fewer.contacts)
            .all(|(a, b)| a.walker == b.walker && a.position_m == b.position_m)
            .then_some(p)
    };
    match system.contacts.len() as isize - old.contacts.len() as isize {
        0 => {
            let change = system.change_from(old, walkers)?;
            modal.updated(&system.a, &change, scale)
        }
        1 => {
            let p = extra(system, old)?;
            let ped = &walkers[system.contacts[p].walker].pedestrian;
            let decoupled = system.with_decoupled(p, walkers);
            let at = system.layout().w(p);
            let wider = modal.with_walker_inserted(
                at,
                ped.stiffness_n_per_m / ped.mass_kg,
                ped.damping_n_s_per_m / ped.mass_kg,
            )?;
            let change = system.change_of_walker(&decoupled, p, walkers)?;
            wider.updated(&system.a, &change, scale)
        }
        -1 => {
            let p = extra(old, system)?;
            let decoupled = old.with_decoupled(p, walkers);
            let change = decoupled.change_of_walker(old, p, walkers)?;
            modal
                .updated(&decoupled.a, &change, &old.state_scale)?
                .without_states(old.layout().w(p), &old.state_scale)?
                .checked_against(&system.a, scale)
        }
        _ => None,
    }
}

/// Step no longer than `max_s` that divides the output step `dt` into equal parts.
fn substep(dt: f64, max_s: f64) -> f64 {
    dt / (dt / max_s * (1.0 - 1e-12)).ceil().max(1.0)
}
