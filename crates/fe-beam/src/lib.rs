//! # fe-beam
//!
//! A finite-element Euler-Bernoulli beam for footbridge decks, condensed to its vertical DOFs
//! as the bridge substructure of the pedestrian-bridge interaction model (Eq. 1 of the paper):
//!
//! ```text
//! M_B ÿ + C_B ẏ + K_B y = L(t) F_con(t)
//! ```
//!
//! * [`spec`]: the beam as described (spans, overhangs, supports, properties, mesh) and its
//!   validation;
//! * [`element`]: Hermite cubic elements (consistent or lumped mass);
//! * [`model`]: assembly and static (Guyan) condensation with the recovery matrix, and the
//!   interpolation row `r(x)` with `v(x) = r(x)·y` that the moving contact uses;
//! * [`modal`]: `K φ = ω² M φ`, M-orthonormal shapes, modal masses by normalisation;
//! * [`damping`]: Rayleigh and modal damping;
//! * [`bridge`]: the bridge file, tuning, and updating to measured frequencies;
//! * [`line`](mod@line): the walking line, `r(x)` on the beam or between stations;
//! * [`external`]: modal and matrix bridges from other FE programs;
//! * [`attach`]: tuned mass dampers and stationary people fixed to the deck, and Den Hartog's
//!   tuning.
//!
//! Conventions (see ARCHITECTURE.md): SI units; x = 0 at the left end of the deck; vertical
//! displacement up positive; DOF order node by node from x = 0.
//!
//! ```
//! use fe_beam::{BeamSpec, CondensedBeam, Mesh, Modes};
//! // A 10 m simply supported beam: f₁ = π/(2L²)·√(EI/m).
//! let spec = BeamSpec::simply_supported(10.0, 1e7, 200.0, Mesh::ElementsPerSpan(20));
//! let beam = CondensedBeam::new(&spec.build()?)?;
//! let f1 = Modes::of(&beam)?.frequencies_hz()[0];
//! let exact = std::f64::consts::PI / (2.0 * 100.0) * (1e7f64 / 200.0).sqrt();
//! assert!((f1 / exact - 1.0).abs() < 1e-6);
//! # Ok::<(), fe_beam::BeamError>(())
//! ```

pub mod attach;
pub mod bridge;
pub mod damping;
pub mod dense;
pub mod element;
pub mod error;
pub mod external;
pub mod line;
pub mod modal;
pub mod model;
pub mod simd;
pub mod spec;

pub use attach::{Attachment, AttachmentKind, DampedMode, DenHartog};
pub use bridge::{
    Bridge, BridgeSpec, LateralBeam, Measured, ModeDirection, Origin, Tuning, UpdateParameter,
    UpdateReport, update,
};
pub use damping::Damping;
pub use error::BeamError;
pub use external::{MatrixBridgeSpec, ModalBridgeSpec};
pub use line::{Interpolation, Stations, WalkingLine};
pub use modal::{ModeShapeField, Modes, Normalisation};
pub use model::{CondensedBeam, FullModel};
pub use pbi_param::{KeyPath, ParameterError};
pub use spec::{BeamSpec, MassMatrix, Mesh, PointMass, Segment, Support};
