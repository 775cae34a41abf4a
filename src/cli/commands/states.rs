//! The commands on state files: `honeycomb`, `disorder`, `hard-case`, `energy`, `export`, `relax`.

use crate::cli::args::*;
use crate::cli::progress::Bar;
use anyhow::{bail, Result};
use monolayer::dynamics::{self, EulerSettings, FireSettings, StabilityGuard};
use monolayer::io_util::{check_output_file, check_output_folder};
use monolayer::observables::ShapeSummary;
use monolayer::provenance::Provenance;
use monolayer::state::{load_state, save_state};
use monolayer::terms::{Evaluation, Model, MonolayerParams};
use monolayer::{HoneycombSpec, Tissue};
use serde_json::json;

/// Write a regular (optionally perturbed) honeycomb state file.
pub fn honeycomb(a: HoneycombArgs) -> Result<()> {
    let HoneycombArgs { nx, ny, h0, jitter, seed, output } = a;
    check_output_file("--output", &output)?;
    let spec = HoneycombSpec { nx, ny, h0, jitter, seed };
    let t = monolayer::honeycomb(&spec)?;
    let prov = Provenance::new("honeycomb", json!({"nx": nx, "ny": ny, "h0": h0, "jitter": jitter, "seed": seed}));
    save_state(&output, &t, Some(prov.to_json()))?;
    eprintln!("wrote {} ({} cells, {} columns)", output.display(), t.n_cells(), t.n_columns());
    Ok(())
}

/// Generate a disordered (or, at small σ, ordered) initial tissue: line-tension noise with T1s.
pub fn disorder(a: DisorderArgs) -> Result<()> {
    let DisorderArgs { nx, ny, sigma, t, dt, seed, h0, output } = a;
    check_output_file("--output", &output)?;
    monolayer::state::check_h0("h0", h0)?;
    let spec = monolayer::protocols::DisorderSpec {
        sigma,
        time: t,
        dt,
        ..monolayer::protocols::DisorderSpec::paper(nx, ny, seed)
    };
    let mut bar = Bar::steps(EulerSettings { dt, time: t, guard: StabilityGuard::default() }.steps());
    let (mut tissue, report) = monolayer::protocols::generate_disorder(&spec, &mut bar)?;
    bar.bar.finish_and_clear();
    if h0 != spec.h0 {
        monolayer::protocols::rescale_height(&mut tissue, h0)?;
    }
    let mut prov = Provenance::new("disorder", json!({"spec": spec, "rescaled_h0": h0})).to_json();
    prov["report"] = serde_json::to_value(&report)?;
    save_state(&output, &tissue, Some(prov))?;
    println!("t1_count   {}", report.t1_count);
    println!("rho        {:.4}", report.shape.rho);
    println!("sides      {:?}", report.shape.side_histogram);
    eprintln!("wrote {}", output.display());
    Ok(())
}

/// Run a named hard case (numerical stability scene) and print its JSON report.
pub fn hard_case(a: HardCaseArgs) -> Result<()> {
    match a {
        HardCaseArgs { name: None, .. } => {
            for c in monolayer::protocols::hard_cases::HARD_CASES {
                println!("{:<20} {}", c.name, c.about);
            }
        }
        HardCaseArgs { name: Some(name), seed } => {
            let case = monolayer::protocols::hard_cases::hard_case(&name)?;
            let report = case.run(seed)?;
            let prov = Provenance::new("hard-case", json!({"name": name, "seed": seed}));
            println!("{}", serde_json::to_string_pretty(&json!({"report": report, "provenance": prov}))?);
        }
    }
    Ok(())
}

/// Print the energy per term, mean shape indices and max |force| of a state.
pub fn energy(a: EnergyArgs) -> Result<()> {
    let EnergyArgs { state, params, json } = a;
    let t = load_state(&state)?;
    let (_, mut model) = params.model(t.h0())?;
    let eval = model.evaluation(&t);
    print_energy(&t, &model, &eval, &params, json)?;
    Ok(())
}

/// Write a tissue as VTK XML (.vtu, for ParaView, VisIt, VTK): a state file, or the end
/// state of a cached run named by its scene file or its key.
pub fn export(a: ExportArgs) -> Result<()> {
    let ExportArgs { state, scene, key, cache, qa0, kp, kv, ascii, output } = a;
    check_output_file("--output", &output)?;
    let (tissue, params, source) = if let Some(path) = state {
        let (tissue, prov) = monolayer::state::load_state_with_provenance(&path)?;
        // Without --qa0, the model `relax` recorded in the state's provenance, if it did.
        let (spec, model_from) = match (qa0, prov.as_ref().and_then(recorded_model)) {
            (Some(qa0), _) => {
                let d = MonolayerParams::default();
                let p = MonolayerParams { kp: kp.unwrap_or(d.kp), kv: kv.unwrap_or(d.kv), qa0 };
                (Some(monolayer::scene::ModelSpec::from_params(p)), "command line")
            }
            (None, Some(recorded)) => (Some(recorded), "state provenance"),
            (None, None) => (None, "none"),
        };
        if let Some(spec) = &spec {
            spec.params().validate()?;
            spec.optional_terms()?;
        }
        (tissue, spec, json!({"state": path.display().to_string(), "model_from": model_from}))
    } else {
        if qa0.is_some() {
            bail!("--qa0, --kp and --kv apply to a state file: a run's scene (--scene, --key) supplies its own model");
        }
        let cache = monolayer::cache::RunCache::new(&cache);
        let (scene, result) = match (scene, key) {
            (Some(path), _) => {
                let scene = read_scene(&path)?;
                let result = cache.get(&scene).ok_or_else(|| {
                    anyhow::anyhow!(
                        "{} has no run in {} (run it first: monolayer run {} --cache {})",
                        path.display(),
                        cache.root().display(),
                        path.display(),
                        cache.root().display()
                    )
                })?;
                (scene, result)
            }
            (None, Some(key)) => cache.get_by_key(&key)?,
            (None, None) => bail!("export needs a state file, --scene FILE or --key KEY"),
        };
        let params = (!scene.model.ape_2d).then(|| scene.model.clone());
        let source = json!({"run": monolayer::cache::RunCache::key(&scene), "scene": scene});
        (result.state.into_computed_tissue()?, params, source)
    };
    if output.extension().is_none_or(|e| e != "vtu") {
        bail!("--output {}: the file name must end in .vtu", output.display());
    }
    let prov = Provenance::new("export", json!({"source": source, "model": params})).to_json();
    let encoding = if ascii { monolayer::vtk::Encoding::Ascii } else { monolayer::vtk::Encoding::Binary };
    let energies = match &params {
        Some(spec) => spec.cell_energies(&tissue)?,
        None => None,
    };
    let doc = monolayer::vtk::vtu(&tissue, energies.as_deref(), &prov, None, encoding);
    monolayer::io_util::write_atomic(&output, &doc)?;
    eprintln!("{} cells; wrote {}", tissue.n_cells(), output.display());
    Ok(())
}

/// Relax a state with explicit Euler (for a time, with T1s on `--t1`) or FIRE (to a force
/// tolerance, at fixed topology).
pub fn relax(a: RelaxArgs) -> Result<()> {
    if a.t1 && matches!(a.integrator, IntegratorArg::Fire) {
        bail!("--t1 applies to --integrator euler: FIRE minimises at fixed topology (it has no trajectory for T1s)");
    }
    let noise = (a.sigma != 0.0 || a.tau != 1.0).then_some(dynamics::LineTensionNoise { sigma: a.sigma, tau: a.tau });
    if let Some(n) = &noise {
        n.validate().map_err(|e| {
            anyhow::anyhow!("{}", e.to_string().replace("noise.sigma", "--sigma").replace("noise.tau", "--tau"))
        })?;
        if matches!(a.integrator, IntegratorArg::Fire) {
            bail!("--sigma applies to --integrator euler: noise needs a time, FIRE minimises");
        }
    }
    check_output_file("--output", &a.output)?;
    if let Some(dir) = &a.trajectory {
        check_output_folder("--trajectory", dir)?;
    }
    let mut tissue = load_state(&a.state)?;
    let (model_params, mut model) = a.params.model(tissue.h0())?;
    if a.trajectory.is_some() && a.every == 0 {
        bail!("--every 0: a frame needs at least one step between frames (allowed: >= 1)");
    }
    let relaxed = match a.integrator {
        IntegratorArg::Euler => relax_euler(&a, noise, model_params, &mut tissue, &mut model)?,
        IntegratorArg::Fire if a.trajectory.is_some() => {
            bail!("--trajectory records Euler steps; use --integrator euler (or export the FIRE result)")
        }
        IntegratorArg::Fire => relax_fire(&a, &mut tissue, &mut model)?,
    };
    write_relaxed(&a, &tissue, &mut model, relaxed)
}

/// What a relaxation did: its report, its settings as its provenance records them, the
/// unconverged FIRE run's error, and the T1s an Euler run with `--t1` made.
struct Relaxed {
    report: dynamics::RelaxReport,
    settings: serde_json::Value,
    unconverged: Option<anyhow::Error>,
    t1_count: Option<u64>,
}

/// `relax --integrator euler`: Euler steps for `--t`, with T1s and line-tension noise when asked
/// for, the progress bar and (with `--trajectory`) the frame writer observing every step.
fn relax_euler(
    a: &RelaxArgs,
    noise: Option<dynamics::LineTensionNoise>,
    model_params: MonolayerParams,
    tissue: &mut Tissue,
    model: &mut Model,
) -> Result<Relaxed> {
    let s = EulerSettings { dt: a.dt, time: a.t, guard: StabilityGuard::default() };
    s.validate()?;
    let mut bar = Bar::steps(s.steps());
    // No Δt halving: the step asked for, or the guard's error naming it.
    let stage = dynamics::EulerStage {
        index: 0,
        settings: s,
        t1: a.t1.then(dynamics::T1Settings::default),
        noise,
        seed: a.seed,
        halvings: 0,
        constraint: dynamics::Constraint::Free,
    };
    let run = match &a.trajectory {
        None => stage.run(tissue, model, &mut bar)?,
        Some(dir) => {
            let input = a.state.display().to_string();
            let prov = Provenance::new(
                "relax --trajectory",
                json!({"input": input, "model": a.params.json(), "dt": a.dt, "t": a.t}),
            )
            .to_json();
            let spec = monolayer::scene::ModelSpec::from_params(model_params);
            let mut frames = monolayer::vtk::Trajectory::new(dir, a.every, Some(spec), prov)?;
            let run = stage.run(tissue, model, &mut (&mut bar, &mut frames))?;
            // The end state, unless the last step was a frame's.
            if !s.steps().is_multiple_of(a.every) {
                frames.frame(tissue, s.steps(), run.report.time)?;
            }
            let n = frames.finish()?;
            eprintln!("{n} frames; wrote {}", dir.join("trajectory.pvd").display());
            run
        }
    };
    bar.bar.finish_and_clear();
    let (report, mut dynamics) = (run.report, run.dynamics);
    let mut t1_count = None;
    if let Some(d) = dynamics.as_mut().filter(|_| a.t1) {
        t1_count = Some(d.t1_count());
        d.resolve_all(tissue)?;
        tissue.canonicalize();
    }
    let t1s = a.t1.then(|| json!({"settings": dynamics::T1Settings::default()}));
    let settings = json!({"integrator": "euler", "dt": a.dt, "t": a.t, "t1": t1s, "noise": noise, "seed": a.seed});
    Ok(Relaxed { report, settings, unconverged: None, t1_count })
}

/// `relax --integrator fire`: FIRE to `--ftol` within `--max-steps`.
fn relax_fire(a: &RelaxArgs, tissue: &mut Tissue, model: &mut Model) -> Result<Relaxed> {
    let s = FireSettings { ftol: a.ftol, max_steps: a.max_steps, ..FireSettings::default() };
    s.validate()?;
    let mut bar = Bar::spinner();
    let run = dynamics::fire_watched(tissue, model, &s, &mut bar, &[], &mut |_, _| false)?;
    bar.bar.finish_and_clear();
    let unconverged = run.clone().converged(a.ftol).err().map(anyhow::Error::from);
    let ended = format!("{:?}", run.termination).to_lowercase();
    let settings = json!({"integrator": "fire", "ftol": a.ftol, "settings": s, "termination": ended});
    Ok(Relaxed { report: run.report, settings, unconverged, t1_count: None })
}

/// Writes the relaxed state with its provenance, then prints what it reached. A FIRE run out of
/// its budget keeps its work: the state it reached is written, marked unconverged in its
/// provenance, and the command exits with status 3.
fn write_relaxed(a: &RelaxArgs, tissue: &Tissue, model: &mut Model, relaxed: Relaxed) -> Result<()> {
    let Relaxed { report, settings, unconverged, t1_count } = relaxed;
    let mut parameters = json!({"input": a.state.display().to_string(), "model": a.params.json()});
    parameters["relaxation"] = settings;
    let mut prov = Provenance::new("relax", parameters).to_json();
    prov["report"] = serde_json::to_value(&report)?;
    prov["converged"] = json!(unconverged.is_none());
    prov["t1_count"] = json!(t1_count);
    let output = &a.output;
    save_state(output, tissue, Some(prov))?;
    if let Some(e) = unconverged {
        eprintln!("wrote the unconverged state to {} (\"converged\": false in its provenance)", output.display());
        return Err(e);
    }
    eprintln!(
        "{}: {} steps, {} evaluations, max |F| = {:.3e}{}; wrote {}",
        report.integrator,
        report.steps,
        report.evaluations,
        report.max_force,
        t1_count.map_or(String::new(), |n| format!(", {n} T1s")),
        output.display()
    );
    let eval = model.evaluation(tissue);
    if !a.json {
        return print_energy(tissue, model, &eval, &a.params, false);
    }
    let energies: serde_json::Map<String, serde_json::Value> =
        model.reported_energies(&eval).iter().map(|(c, v)| (c.name().to_string(), json!(v))).collect();
    let out = json!({
        "output": output.display().to_string(),
        "report": report,
        "t1_count": t1_count,
        "energies": energies,
        "total": eval.reported,
        "shape": ShapeSummary::of(tissue),
        "max_force": eval.max_force(),
    });
    println!("{}", serde_json::to_string(&out)?);
    if !eval.reported.is_finite() {
        bail!("the energy is not finite");
    }
    Ok(())
}

/// The energies, shapes and largest force of a state, and the model they were computed with (its
/// defaults included, so that no output hides the q_a0 it assumed).
fn print_energy(t: &Tissue, model: &Model, eval: &Evaluation, params: &ParamArgs, as_json: bool) -> Result<()> {
    let shape = ShapeSummary::of(t);
    // Every reported component of the model's terms, in the model's order.
    let terms = model.reported_energies(eval);
    if as_json {
        let mut out = serde_json::Map::new();
        for (component, e) in terms.iter() {
            out.insert(component.name().to_string(), json!(e));
        }
        out.insert("total".into(), json!(eval.reported));
        out.insert("mean_qa".into(), json!(shape.qa.mean));
        out.insert("mean_qb".into(), json!(shape.qb.mean));
        out.insert("max_force".into(), json!(eval.max_force()));
        let forces: Vec<[f64; 4]> = eval.gradient.iter().map(|g| g.map(|x| -x)).collect();
        out.insert("forces".into(), json!(forces));
        out.insert("model".into(), params.json());
        println!("{}", serde_json::to_string(&out)?);
    } else {
        for (component, e) in terms.iter() {
            println!("{:<10} {e:.12}", component.name());
        }
        println!("{:<10} {:.12}", "total", eval.reported);
        println!("{:<10} {:.6}", "mean_qa", shape.qa.mean);
        println!("{:<10} {:.6}", "mean_qb", shape.qb.mean);
        println!("{:<10} {:.3e}", "max_force", eval.max_force());
        println!(
            "{:<10} kp = {}, kv = {}, qa0 = {}{} (set with --kp, --kv, --qa0)",
            "model",
            params.kp,
            params.kv,
            params.qa0,
            if params.small_angle { ", small-angle term" } else { "" }
        );
    }
    if !eval.reported.is_finite() {
        bail!("the energy is not finite");
    }
    Ok(())
}

/// The 3D model a state's provenance records (`relax` writes `parameters.model` with k_p, k_V,
/// q_a0 and its optional terms), if it records one.
fn recorded_model(provenance: &serde_json::Value) -> Option<monolayer::scene::ModelSpec> {
    let m = provenance.get("parameters")?.get("model")?;
    let get = |k: &str| m.get(k).and_then(serde_json::Value::as_f64);
    let mut spec =
        monolayer::scene::ModelSpec::from_params(MonolayerParams { kp: get("kp")?, kv: get("kv")?, qa0: get("qa0")? });
    if let Some(terms) = m.get("terms") {
        spec.terms = monolayer::terms::catalog::with_defaults(serde_json::from_value(terms.clone()).ok()?);
    }
    Some(spec)
}
