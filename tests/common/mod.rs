//! Shared helpers of the integration tests.
#![allow(dead_code)]

use monolayer::terms::{EnergyTerm, Model};
use monolayer::{honeycomb, HoneycombSpec, Tissue};

/// A perturbed honeycomb.
pub fn jittered(nx: usize, ny: usize, h0: f64, jitter: f64, seed: u64) -> Tissue {
    honeycomb(&HoneycombSpec { nx, ny, h0, jitter, seed }).unwrap()
}

/// Energy of a single-term model.
pub fn energy_of(model: &mut Model, t: &Tissue) -> f64 {
    model.evaluation(t).total
}

/// Largest relative error between the analytic gradient and central differences over every
/// coordinate: `max_i |g_i − g_fd,i| / max(max_i |g_i|, floor)`.
pub fn gradient_error(term: impl EnergyTerm + Clone + 'static, t: &Tissue, h: f64) -> f64 {
    model_gradient_error(Model::new().with(term), t, h)
}

/// [`gradient_error`] of a whole model (the derivative of its total energy, reported or not).
pub fn model_gradient_error(mut model: Model, t: &Tissue, h: f64) -> f64 {
    let eval = model.evaluation(t);
    let scale = eval.gradient.iter().flatten().fold(0.0f64, |m, g| m.max(g.abs())).max(1e-8);
    let mut worst: f64 = 0.0;
    let mut probe = t.clone();
    for i in 0..t.n_columns() {
        for d in 0..4 {
            let x0 = probe.columns()[i][d];
            probe.columns_mut()[i][d] = x0 + h;
            let ep = energy_of(&mut model, &probe);
            probe.columns_mut()[i][d] = x0 - h;
            let em = energy_of(&mut model, &probe);
            probe.columns_mut()[i][d] = x0;
            let fd = (ep - em) / (2.0 * h);
            worst = worst.max((fd - eval.gradient[i][d]).abs() / scale);
        }
    }
    worst
}
