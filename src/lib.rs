//! # monolayer
//!
//! The reference reproducibility suite for the 3D apicobasal vertex model of epithelial
//! monolayers of Rozman, Krajnc and Ziherl, *Basolateral mechanics prevents rigidity transition
//! in epithelial monolayers*. The model, every protocol and every figure are specified in
//! `docs/model.md` of the repository; this crate is the engine:
//!
//! - [`state`]: the periodic box, vertex columns, cells and their compiled topology;
//! - [`geometry`]: reference measurements of cells (perimeters, areas, lateral areas, volumes);
//! - [`terms`]: the energy terms, one type each, and the [`terms::Model`] that sums those a scene
//!   enables;
//! - [`dynamics`]: explicit Euler and FIRE, with blow-up detection;
//! - [`observables`]: the reduced numbers the figures plot; [`analysis`]: seed statistics, the
//!   harmonic fit, the Pareto front and the Euler stability limit;
//! - [`scene`], [`cache`]: seeded scenes and the run cache;
//! - [`studies`]: the presets and the paper's sweeps as scenes; [`figures`]: the figure registry,
//!   each figure rendering its sweeps' results;
//! - [`plan`], [`slurm`]: the runs figures need as plan lines, and SLURM job arrays over them;
//! - [`claims`]: the paper's eleven claims as checks on a preset's runs, and the 2D rigidity
//!   transition located by bisection.
//!
//! ```
//! use monolayer::{honeycomb, HoneycombSpec, terms::{Model, MonolayerParams}};
//! let tissue = honeycomb(&HoneycombSpec::regular(12, 12, 1.5)).unwrap();
//! let mut model = Model::monolayer(&MonolayerParams { kp: 10.0, kv: 100.0, qa0: 3.0 }, 1.5);
//! let eval = model.evaluation(&tissue);
//! assert!(eval.max_force() < 1e-12); // the regular honeycomb is an equilibrium
//! ```

#![warn(missing_docs)]
// Kernels loop over lane indices on purpose: each index addresses several arrays at once, which is
// the form the vectoriser turns into packed instructions.
#![allow(clippy::needless_range_loop)]

pub mod analysis;
pub mod cache;
pub mod claims;
pub mod dynamics;
pub mod error;
pub mod figures;
pub mod geometry;
pub mod io_util;
pub mod observables;
pub mod plan;
pub mod protocols;
pub mod provenance;
pub mod scene;
pub mod simd;
pub mod slurm;
pub mod state;
pub mod studies;
pub mod table;
pub mod terms;
pub mod units;
pub mod vtk;

pub use state::{hexagon_edge, honeycomb, HoneycombSpec, PeriodicBox, Tissue};
