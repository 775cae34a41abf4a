//! How fast the shape relaxation with T1s converges on a large tissue: relaxes a disordered state
//! (e.g. the 1024-cell tissue of `monolayer disorder --nx 32 --ny 32 --t 1000`) with the shape
//! protocol (3D model with k_p = 10, k_V = 100, the small-angle term, T1s, Euler Δt = 10⁻³) to
//! t = 1000 at each q_a0 given, and prints the observables of the shape figures at t = 10, 30,
//! 100, 300 and 1000: mean q_a, q_b, ρ, energy per cell, T1s so far.
//!
//! `cargo run --release --example relaxation_convergence -- STATE.json 3.0 3.81 3.95`

use monolayer::dynamics::{EulerSettings, EulerStepper, StabilityGuard, StepHook, T1Settings, TissueDynamics};
use monolayer::observables::ShapeSummary;
use monolayer::terms::{Model, MonolayerParams, SmallAngleRepulsion};

fn main() -> anyhow::Result<()> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    anyhow::ensure!(args.len() >= 2, "usage: relaxation_convergence STATE.json QA0...");
    let base = monolayer::state::load_state(std::path::Path::new(&args[0]))?;
    let checkpoints = [10.0, 30.0, 100.0, 300.0, 1000.0];
    println!("qa0,t,mean_qa,mean_qb,rho,energy_per_cell,t1_count,seconds");
    for q in &args[1..] {
        let qa0: f64 = q.parse()?;
        let mut t = base.clone();
        let p = MonolayerParams { kp: 10.0, kv: 100.0, qa0 };
        let angle = SmallAngleRepulsion::new(1.0, 0.05, 0.01);
        let mut model = Model::monolayer(&p, t.h0()).with(angle);
        let mut hook = TissueDynamics::new(Some(T1Settings::default()), None, 1);
        let settings = EulerSettings { dt: 1e-3, time: 1000.0, guard: StabilityGuard::default() };
        let start = std::time::Instant::now();
        let mut stepper = EulerStepper::new(&mut t, &mut model, &settings, &mut hook as &mut dyn StepHook)?;
        for &until in &checkpoints {
            while stepper.time() < until - 0.5 * settings.dt {
                stepper.step(&mut t, &mut model, &mut hook)?;
            }
            let s = ShapeSummary::of(&t);
            let w = model.reported_energies(stepper.evaluation()).iter().map(|e| e.1).sum::<f64>();
            println!(
                "{qa0},{until},{:.8},{:.8},{:.6},{:.10},{},{:.1}",
                s.qa.mean,
                s.qb.mean,
                s.rho,
                w / t.n_cells() as f64,
                hook.t1_count(),
                start.elapsed().as_secs_f64()
            );
        }
    }
    Ok(())
}
