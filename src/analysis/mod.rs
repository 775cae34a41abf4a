//! Numerical analysis of results: statistics over seed ensembles, the harmonic fit of the
//! shear protocol, the Pareto front of a cost study, and the Euler stability limit. Below the
//! protocols and studies that use them; nothing here runs a scene.

pub mod fit;
pub mod pareto;
pub mod stability;
pub mod statistics;
