//! The integration tests of pbi-core (the solver against independent integrators, energy,
//! the secular decomposition, the cache, limits, plug-ins): one binary, each file a module
//! (one link and one monomorphisation of the dependencies' generics instead of one per file).

mod attached;
mod cache;
mod crowd_modes;
mod determinism;
mod energy;
mod exact_vs_reference;
mod impulse;
mod limits;
mod plugin;
mod secular;
mod structured;
mod support;
mod update;
