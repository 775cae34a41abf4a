//! Bad input, tried as a hostile user would: state files, command-line values, scenes, plan
//! lines and SLURM options. Every case must be refused with exit status 1 (an error) or 2 (a bad
//! command line), never a panic or an abort; the message must name the field, cell, column or
//! file at fault; and nothing may be written where the command would have written its output.

use serde_json::{json, Value};
use std::path::{Path, PathBuf};
use std::process::Command;

fn dir() -> PathBuf {
    let d = std::env::temp_dir().join(format!("monolayer-bad-input-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// One bad input: the command line (`{dir}` is replaced by the case's folder), the exit status
/// and what the message must say.
struct Case {
    name: String,
    args: Vec<String>,
    status: i32,
    says: Vec<&'static str>,
}

fn case(name: impl Into<String>, args: &str, status: i32, says: &[&'static str]) -> Case {
    Case { name: name.into(), args: args.split_whitespace().map(String::from).collect(), status, says: says.to_vec() }
}

/// A valid 4 × 4 honeycomb state, as JSON.
fn valid_state(dir: &Path) -> Value {
    let path = dir.join("valid.json");
    let out = Command::new(env!("CARGO_BIN_EXE_monolayer"))
        .args(["honeycomb", "--nx", "4", "--ny", "4", "--jitter", "0.02", "--seed", "2", "-o"])
        .arg(&path)
        .output()
        .unwrap();
    assert!(out.status.success());
    serde_json::from_str(&std::fs::read_to_string(&path).unwrap()).unwrap()
}

/// State files, each refused by `energy` and by `relax` (which must not write its output).
fn state_cases(dir: &Path) -> Vec<Case> {
    let valid = valid_state(dir);
    let edit = |f: &dyn Fn(&mut Value)| {
        let mut v = valid.clone();
        f(&mut v);
        v.to_string()
    };
    let n_columns = valid["columns"].as_array().unwrap().len();
    let texts: Vec<(&str, String, Vec<&'static str>)> = vec![
        ("not JSON", "{box: 1".into(), vec!["parsing state file"]),
        ("empty file", String::new(), vec!["parsing state file", "EOF"]),
        ("top-level array", "[1, 2]".into(), vec!["parsing state file", "invalid type"]),
        ("no box", edit(&|v| drop(v.as_object_mut().unwrap().remove("box"))), vec!["missing field `box`"]),
        ("no cells", edit(&|v| drop(v.as_object_mut().unwrap().remove("cells"))), vec!["missing field `cells`"]),
        ("box of one side", edit(&|v| v["box"] = json!([3.0])), vec!["invalid length 1"]),
        ("negative Lx", edit(&|v| v["box"][0] = json!(-3.0)), vec!["box[0] (Lx) = -3 is out of range"]),
        ("zero Ly", edit(&|v| v["box"][1] = json!(0.0)), vec!["box[1] (Ly) = 0 is out of range"]),
        ("box as text", edit(&|v| v["box"][0] = json!("wide")), vec!["invalid type: string \"wide\""]),
        ("zero h0", edit(&|v| v["h0"] = json!(0.0)), vec!["h0 = 0 is out of range"]),
        ("tiny h0", edit(&|v| v["h0"] = json!(1e-300)), vec!["h0 = 1e-300 is out of range", "between 0.001 and 1000"]),
        ("huge h0", edit(&|v| v["h0"] = json!(1e300)), vec!["h0 = 1e300 is out of range", "between 0.001 and 1000"]),
        (
            "box of 1e308",
            edit(&|v| v["box"][0] = json!(1e308)),
            vec!["box[0] (Lx) = 1e308 is out of range", "at most 1e6"],
        ),
        ("negative h0", edit(&|v| v["h0"] = json!(-1.5)), vec!["h0 = -1.5 is out of range"]),
        ("column of three numbers", edit(&|v| v["columns"][3] = json!([0.1, 0.2, 0.3])), vec!["invalid length 3"]),
        ("column as text", edit(&|v| v["columns"][3][1] = json!("x")), vec!["invalid type: string \"x\""]),
        ("number beyond f64", valid.to_string().replacen("\"h0\":1.5", "\"h0\":1e400", 1), vec!["number out of range"]),
        ("no cells at all", edit(&|v| v["cells"] = json!([])), vec!["the tissue has no cells"]),
        ("two-column ring", edit(&|v| v["cells"][1] = json!([0, 1])), vec!["cell 1: ring has 2 columns"]),
        (
            "ring index out of range",
            edit(&|v| v["cells"][2][0] = json!(n_columns + 7)),
            vec!["cell 2: column index", "out of range"],
        ),
        ("negative ring index", edit(&|v| v["cells"][2][0] = json!(-1)), vec!["invalid value: integer `-1`"]),
        (
            "column twice in a row",
            edit(&|v| {
                let c = v["cells"][3][0].clone();
                v["cells"][3][1] = c;
            }),
            vec!["cell 3", "appears twice in a row"],
        ),
        (
            "reversed ring",
            edit(&|v| v["cells"][5].as_array_mut().unwrap().reverse()),
            vec!["cell 5: the ring is clockwise"],
        ),
        (
            "every ring reversed",
            edit(&|v| v["cells"].as_array_mut().unwrap().iter_mut().for_each(|r| r.as_array_mut().unwrap().reverse())),
            vec!["cell 0: the ring is clockwise"],
        ),
        (
            "a cell removed",
            edit(&|v| drop(v["cells"].as_array_mut().unwrap().remove(4))),
            vec!["belongs to this cell only"],
        ),
        (
            "a cell twice",
            edit(&|v| {
                let c = v["cells"][0].clone();
                v["cells"].as_array_mut().unwrap().push(c);
            }),
            vec!["cells 0 and ", "both traverse edge"],
        ),
        (
            "two entries of a ring swapped",
            edit(&|v| {
                let ring = v["cells"][0].as_array_mut().unwrap();
                ring.swap(1, 2);
            }),
            vec!["cells 0 and ", "both traverse edge", "one of the two rings is out of order"],
        ),
        ("basal point far away", edit(&|v| v["columns"][4] = json!([1e6, 0.5, 1e6, 0.5])), vec!["column 4: basal x_b"]),
        ("tilted column", edit(&|v| v["columns"][6][1] = json!(-40.0)), vec!["column 6: the apical point", "along y"]),
        (
            "unused column",
            edit(&|v| v["columns"].as_array_mut().unwrap().push(json!([0.5, 0.5, 0.5, 0.5]))),
            vec!["is used by no cell", "spare_columns"],
        ),
        ("spare that does not exist", edit(&|v| v["spare_columns"] = json!([n_columns + 3])), vec!["does not exist"]),
        ("spare used by a cell", edit(&|v| v["spare_columns"] = json!([0])), vec!["column 0 is used by a cell"]),
        (
            "spare listed twice",
            edit(&|v| {
                v["columns"].as_array_mut().unwrap().push(json!([0.5, 0.5, 0.5, 0.5]));
                v["spare_columns"] = json!([n_columns, n_columns]);
            }),
            vec!["is listed twice"],
        ),
        (
            "tensions of the wrong length",
            edit(&|v| v["junction_tensions"] = json!([1.0, 2.0])),
            vec!["junction_tensions has 2 entries"],
        ),
        ("tensions as text", edit(&|v| v["junction_tensions"] = json!("high")), vec!["invalid type: string \"high\""]),
        ("cells as an object", edit(&|v| v["cells"] = json!({"a": 1})), vec!["invalid type: map"]),
    ];
    let mut cases = Vec::new();
    for (k, (name, text, says)) in texts.into_iter().enumerate() {
        let path = dir.join(format!("state-{k}.json"));
        std::fs::write(&path, text).unwrap();
        let p = path.display();
        cases.push(case(format!("state file: {name} (energy)"), &format!("energy {p}"), 1, &says));
        if k % 3 == 0 {
            // And through `relax`, which must not write its output.
            cases.push(case(
                format!("state file: {name} (relax)"),
                &format!("relax {p} --t 0.01 -o {{out}}"),
                1,
                &says,
            ));
        }
    }
    let missing = dir.join("missing.json");
    cases.push(case("state file: missing", &format!("energy {}", missing.display()), 1, &["reading state file"]));
    cases.push(case("state file: a folder", &format!("energy {}", dir.display()), 1, &["reading state file"]));
    cases
}

/// Command-line values out of range.
fn cli_cases(dir: &Path) -> Vec<Case> {
    let state = dir.join("valid.json");
    let s = state.display();
    let afile = dir.join("a-file");
    std::fs::write(&afile, "not a folder").unwrap();
    let a = afile.display();
    vec![
        case("honeycomb: nx 2", "honeycomb --nx 2 -o {out}", 1, &["nx = 2 is out of range"]),
        case("honeycomb: odd ny", "honeycomb --ny 5 -o {out}", 1, &["ny = 5 is out of range", "even"]),
        case("honeycomb: huge nx", "honeycomb --nx 9223372036854775807 --ny 4 -o {out}", 1, &["at most 2^20"]),
        case("honeycomb: 10^10 cells", "honeycomb --nx 100000 --ny 100000 -o {out}", 1, &["nx × ny", "at most 2^20"]),
        case("honeycomb: negative nx", "honeycomb --nx -1 -o {out}", 2, &["invalid value '-1' for '--nx"]),
        case("honeycomb: nx not a number", "honeycomb --nx many -o {out}", 2, &["invalid value 'many'"]),
        case("honeycomb: negative jitter", "honeycomb --jitter -0.1 -o {out}", 1, &["jitter = -0.1 is out of range"]),
        case("honeycomb: jitter too large", "honeycomb --jitter 10 -o {out}", 1, &["jitter = 10 is out of range"]),
        case("honeycomb: h0 1e308", "honeycomb --h0 1e308 -o {out}", 1, &["h0 = 1", "between 0.001 and 1000"]),
        case("honeycomb: h0 0", "honeycomb --h0 0 -o {out}", 1, &["h0 = 0 is out of range"]),
        case("honeycomb: h0 NaN", "honeycomb --h0 NaN -o {out}", 1, &["h0 = NaN is out of range"]),
        case("honeycomb: no output", "honeycomb --nx 4", 2, &["--output"]),
        case("disorder: negative sigma", "disorder --sigma -1 -o {out}", 1, &["sigma = -1 is out of range"]),
        case("disorder: dt 0", "disorder --dt 0 -o {out}", 1, &["dt = 0 is out of range"]),
        case("disorder: t shorter than a step", "disorder --t 0.0001 -o {out}", 1, &["t = 0.0001 is out of range"]),
        case("disorder: negative h0", "disorder --nx 4 --ny 4 --h0 -1 -o {out}", 1, &["h0 = -1 is out of range"]),
        case("disorder: nx 2", "disorder --nx 2 -o {out}", 1, &["nx = 2 is out of range"]),
        case("disorder: huge tissue", "disorder --nx 5000 --ny 5000 -o {out}", 1, &["at most 2^20"]),
        case("relax: t shorter than a step", &format!("relax {s} --dt 0.1 --t 0.01 -o {{out}}"), 1, &["t = 0.01"]),
        case("relax: t 1e300", &format!("relax {s} --t 1e300 -o {{out}}"), 1, &["steps", "out of range"]),
        case("relax: negative dt", &format!("relax {s} --dt -1 -o {{out}}"), 1, &["dt = -1 is out of range"]),
        case(
            "relax: T1s under FIRE",
            &format!("relax {s} --t1 --integrator fire -o {{out}}"),
            1,
            &["--t1 applies to --integrator euler"],
        ),
        case("relax: dt NaN", &format!("relax {s} --dt NaN -o {{out}}"), 1, &["dt = NaN is out of range"]),
        case("relax: ftol 0", &format!("relax {s} --integrator fire --ftol 0 -o {{out}}"), 1, &["ftol = 0"]),
        case("relax: ftol inf", &format!("relax {s} --integrator fire --ftol inf -o {{out}}"), 1, &["ftol = inf"]),
        case(
            "relax: no budget",
            &format!("relax {s} --integrator fire --max-steps 0 -o {{out}}"),
            1,
            &["max_steps = 0"],
        ),
        case("relax: negative qa0", &format!("relax {s} --qa0 -1 -o {{out}}"), 1, &["qa0 = -1 is out of range"]),
        case("relax: negative kp", &format!("relax {s} --kp -1 -o {{out}}"), 1, &["kp = -1 is out of range"]),
        case("relax: kv NaN", &format!("relax {s} --kv NaN -o {{out}}"), 1, &["kv = NaN is out of range"]),
        case(
            "energy: unknown term",
            &format!("energy {s} --term elastic_basal"),
            1,
            &["model.terms.elastic_basal", "basal_perimeter"],
        ),
        case(
            "energy: term parameter without value",
            &format!("energy {s} --term basal_perimeter:qb0"),
            2,
            &["PARAM=VALUE"],
        ),
        case(
            "energy: term parameter as text",
            &format!("energy {s} --term basal_perimeter:qb0=x"),
            2,
            &["not a number"],
        ),
        case(
            "energy: term without its required parameter",
            &format!("energy {s} --term basal_perimeter:kpb=1"),
            1,
            &["model.terms.basal_perimeter.qb0: required"],
        ),
        case(
            "energy: term twice",
            &format!("energy {s} --term basal_perimeter:qb0=3.8 --term basal_perimeter:qb0=3.9"),
            1,
            &["--term basal_perimeter is given twice"],
        ),
        case(
            "relax: term parameter out of range",
            &format!("relax {s} --term basal_perimeter:qb0=-1 -o {{out}}"),
            1,
            &["model.terms.basal_perimeter.qb0 = -1 is out of range", "0 to 100"],
        ),
        case("relax: every 0", &format!("relax {s} --trajectory {{dir}}/tr --every 0 -o {{out}}"), 1, &["--every 0"]),
        case(
            "relax: FIRE trajectory",
            &format!("relax {s} --integrator fire --trajectory {{dir}}/tr -o {{out}}"),
            1,
            &["--trajectory records Euler steps"],
        ),
        case("relax: unknown integrator", &format!("relax {s} --integrator verlet -o {{out}}"), 2, &["verlet"]),
        case("relax: unknown flag", &format!("relax {s} --no-such-flag -o {{out}}"), 2, &["--no-such-flag"]),
        case("relax: output is a folder", &format!("relax {s} --t 0.01 -o {}", dir.display()), 1, &["it is a folder"]),
        case("energy: qa0 inf", &format!("energy {s} --qa0 inf"), 1, &["qa0 = inf is out of range"]),
        case("energy: qa0 1e308", &format!("energy {s} --qa0 1e308"), 1, &["qa0 = 1e308 is out of range", "0 to 100"]),
        case("energy: kp 1e308", &format!("energy {s} --kp 1e308"), 1, &["kp = 1e308 is out of range", "0 to 1e6"]),
        case("energy: kv 1e308", &format!("energy {s} --kv 1e308"), 1, &["kv = 1e308 is out of range", "0 to 1e6"]),
        case("relax: kp 1e308", &format!("relax {s} --kp 1e308 -o {{out}}"), 1, &["kp = 1e308 is out of range"]),
        case("relax: output under a file", &format!("relax {s} -o {a}/out"), 1, &["is a file, not a folder"]),
        case(
            "relax: trajectory under a file",
            &format!("relax {s} --trajectory {a}/tr -o {{out}}"),
            1,
            &["--trajectory", "is a file, not a folder"],
        ),
        case(
            "disorder: output under a file",
            &format!("disorder --nx 4 --ny 4 -o {a}/out"),
            1,
            &["is a file, not a folder"],
        ),
        case("honeycomb: output under a file", &format!("honeycomb -o {a}/out"), 1, &["is a file, not a folder"]),
        case(
            "honeycomb: a 256-byte name",
            &format!("honeycomb -o {{dir}}/{}", "o".repeat(256)),
            1,
            &["256 bytes", "at most 255"],
        ),
        case("export: kp without qa0", &format!("export {s} --kp=-5 -o {{out}}.vtu"), 2, &["--qa0"]),
        case(
            "export: a model for a cached run",
            "export --key deadbeef --qa0 3 --cache {dir}/c -o {out}.vtu",
            1,
            &["apply to a state file"],
        ),
        case("export: negative qa0", &format!("export {s} --qa0 -1 -o {{out}}.vtu"), 1, &["qa0 = -1 is out of range"]),
        case("export: wrong extension", &format!("export {s} -o {{out}}"), 1, &[".vtu"]),
        case("export: bad key", "export --key zz/../x --cache {dir}/c -o {out}.vtu", 1, &["run key", "hexadecimal"]),
        case("export: missing key", "export --key deadbeef --cache {dir}/c -o {out}.vtu", 1, &["deadbeef.json"]),
        case("export: nothing to export", "export -o {out}.vtu", 1, &["export needs a state file"]),
        case("run: no scene", "run --cache {dir}/c", 1, &["no scene given"]),
        case("run: missing scene file", "run {dir}/none.toml --cache {dir}/c", 1, &["none.toml"]),
        case(
            "run: jobs 0",
            &format!("run {}/../scene-0.toml --jobs 0", dir.display()),
            1,
            &["--jobs = 0 is out of range"],
        ),
        case("run: jobs 10^6", "run x.toml --jobs 1000000", 1, &["--jobs = 1000000 is out of range"]),
        case(
            "run: series every 0",
            &format!("run {}/../scene-0.toml --series {{out}} --every 0", dir.display()),
            1,
            &["--every 0", "allowed: >= 1"],
        ),
        case(
            "run: series of two scenes",
            &format!("run {d}/../scene-0.toml {d}/../scene-0.toml --series {{out}}", d = dir.display()),
            1,
            &["--series records one scene; 2 were given"],
        ),
        case("figure: unknown id", "figure fig9 -o {out}", 1, &["unknown figure \"fig9\""]),
        case("figure: unknown preset", "figure fig2 --preset huge -o {out}", 2, &["huge"]),
        case(
            "figure: cache is a file",
            &format!("figure fig2 --preset smoke --cache {a} -o {{out}}"),
            1,
            &["it is a file, not a cache folder"],
        ),
        case("figure: force and cache-only", "figure fig2 --force --cache-only -o {out}", 2, &["--cache-only"]),
        case(
            "figure: cache-only on an empty cache",
            "figure fig2 --preset smoke --cache {dir}/empty --cache-only -o {out}",
            1,
            &["not in the cache", "monolayer plan"],
        ),
        case(
            "claims: cache is a file",
            &format!("claims --preset smoke --cache {a} -o {{out}}"),
            1,
            &["it is a file, not a cache folder"],
        ),
        case("plan: unknown id", "plan figS11 -o {out}", 1, &["unknown figure \"figS11\""]),
        case(
            "plan: cache is a file",
            &format!("plan fig2 --cache {a} -o {{out}}"),
            1,
            &["it is a file, not a cache folder"],
        ),
        case(
            "plan: output under a file",
            &format!("plan fig2 --cache {{dir}}/c -o {a}/out"),
            1,
            &["is a file, not a folder"],
        ),
        case(
            "claims: cache-only on a file",
            &format!("claims --preset smoke --cache {a} --cache-only -o {{out}}"),
            1,
            &["it is a file, not a cache folder"],
        ),
        case(
            "figure: output under a file",
            &format!("figure fig2 --preset smoke --cache {{dir}}/c -o {a}/out"),
            1,
            &["is a file, not a folder"],
        ),
        case(
            "claims: output under a file",
            &format!("claims --preset smoke --cache {{dir}}/c -o {a}/out"),
            1,
            &["is a file, not a folder"],
        ),
        case("hard-case: unknown", "hard-case nosuch", 1, &["unknown hard case \"nosuch\""]),
    ]
}

/// Scene files, each refused by `run` before any work.
fn scene_cases(dir: &Path) -> Vec<Case> {
    let base = "seed = 1\n[tissue]\nkind = \"honeycomb\"\nnx = 4\nny = 4\nh0 = 1.5\njitter = 0.05\nseed = 1\n\
                [model]\nqa0 = 3.0\n[[stages]]\nintegrator = { kind = \"fire\", ftol = 1e-8 }\n";
    let disorder = "seed = 1\n[tissue]\nkind = \"disorder\"\nnx = 4\nny = 4\nh0 = 1.5\nsigma = 0.35\ntau = 1.0\n\
                    kv = 100.0\ntime = 1.0\ndt = 1e-3\nseed = 1\nt1 = { threshold = 0.01, t4 = 0.02, split = 0.001 }\n\
                    [model]\nqa0 = 3.8\n[[stages]]\nintegrator = { kind = \"euler\", dt = 1e-3, time = 1.0 }\n";
    let texts: Vec<(&str, String, Vec<&'static str>)> = vec![
        ("not TOML", "seed = = 1".into(), vec!["scene-0.toml: invalid scene: TOML parse error"]),
        ("unknown field", format!("colour = 3\n{base}"), vec!["unknown field `colour`"]),
        (
            "seed as text",
            base.replace("seed = 1\n[tissue]", "seed = \"one\"\n[tissue]"),
            vec!["invalid type: string \"one\""],
        ),
        ("negative seed", base.replacen("seed = 1", "seed = -1", 1), vec!["seed = -1", "expected u64"]),
        (
            "no tissue",
            base.replace("[tissue]\nkind = \"honeycomb\"\nnx = 4\nny = 4\nh0 = 1.5\njitter = 0.05\nseed = 1\n", ""),
            vec!["missing field `tissue`"],
        ),
        ("unknown tissue kind", base.replace("kind = \"honeycomb\"", "kind = \"voronoi\""), vec!["voronoi"]),
        ("honeycomb nx 2", base.replace("nx = 4", "nx = 2"), vec!["nx = 2 is out of range"]),
        ("honeycomb huge", base.replace("nx = 4", "nx = 4000000000"), vec!["at most 2^20"]),
        ("honeycomb h0 0", base.replace("h0 = 1.5", "h0 = 0.0"), vec!["h0 = 0 is out of range"]),
        ("honeycomb jitter NaN", base.replace("jitter = 0.05", "jitter = nan"), vec!["jitter = NaN is out of range"]),
        ("negative qa0", base.replace("qa0 = 3.0", "qa0 = -3.0"), vec!["qa0 = -3 is out of range"]),
        ("kp inf", base.replace("qa0 = 3.0", "qa0 = 3.0\nkp = inf"), vec!["kp = inf is out of range"]),
        ("model unknown field", base.replace("qa0 = 3.0", "qa0 = 3.0\nka = 1.0"), vec!["unknown field `ka`"]),
        (
            "unknown optional term",
            base.replace("qa0 = 3.0", "qa0 = 3.0\nterms = { elastic_basal = {} }"),
            vec!["model.terms.elastic_basal: the optional terms are basal_perimeter"],
        ),
        (
            "optional term's unknown parameter",
            base.replace("qa0 = 3.0", "qa0 = 3.0\nterms = { basal_perimeter = { qb0 = 3.8, kb = 1.0 } }"),
            vec!["model.terms.basal_perimeter.kb: not a parameter", "kpb, qb0"],
        ),
        (
            "optional term without its required parameter",
            base.replace("qa0 = 3.0", "qa0 = 3.0\nterms = { basal_perimeter = { kpb = 1.0 } }"),
            vec!["model.terms.basal_perimeter.qb0: required"],
        ),
        (
            "optional term's modulus inf",
            base.replace("qa0 = 3.0", "qa0 = 3.0\nterms = { basal_perimeter = { kpb = inf, qb0 = 3.8 } }"),
            vec!["model.terms.basal_perimeter.kpb = inf is out of range", "0 to 1e6"],
        ),
        (
            "optional term with the 2D model",
            base.replace("qa0 = 3.0", "qa0 = 3.0\nape_2d = true\nterms = { basal_perimeter = { qb0 = 3.8 } }"),
            vec!["model.terms.basal_perimeter: absent with ape_2d"],
        ),
        (
            "no stages",
            base.replace("[[stages]]\nintegrator = { kind = \"fire\", ftol = 1e-8 }\n", ""),
            vec!["stages = 0 is out of range"],
        ),
        ("ftol 0", base.replace("ftol = 1e-8", "ftol = 0.0"), vec!["ftol = 0 is out of range"]),
        ("unknown integrator", base.replace("kind = \"fire\"", "kind = \"verlet\""), vec!["verlet"]),
        ("Euler dt 0", disorder.replace("dt = 1e-3, time", "dt = 0.0, time"), vec!["dt = 0 is out of range"]),
        (
            "Euler shorter than a step",
            disorder.replace("time = 1.0 }", "time = 1e-5 }"),
            vec!["t = 1e-5 is out of range"],
        ),
        (
            "disorder sigma negative",
            disorder.replace("sigma = 0.35", "sigma = -0.35"),
            vec!["sigma = -0.35 is out of range"],
        ),
        ("disorder kv negative", disorder.replace("kv = 100.0", "kv = -1.0"), vec!["kv = -1 is out of range"]),
        (
            "disorder unknown field",
            disorder.replace("tau = 1.0", "tau = 1.0\ntaus = 2.0"),
            vec!["unknown field `taus`"],
        ),
        ("T1 threshold NaN", disorder.replace("threshold = 0.01", "threshold = nan"), vec!["t1.threshold = NaN"]),
        ("T1 split above threshold", disorder.replace("split = 0.001", "split = 0.05"), vec!["t1.split = 0.05"]),
        (
            "small-angle alpha0 too large",
            disorder.replace("qa0 = 3.8", "qa0 = 3.8\nsmall_angle = { alpha0 = 4.0 }"),
            vec!["model.small_angle.alpha0 = 4 is out of range"],
        ),
        (
            "shear strains that do not determine a parabola",
            format!(
                "{base}[protocol]\nkind = \"pure_shear\"\nstrains = [0.98, 1.02, 0.98, 1.02]\n\
                 relax = {{ kind = \"fire\", ftol = 1e-8 }}\n"
            ),
            vec!["protocol.strains (condition number of the harmonic fit) = ", "at least 3 distinct strains"],
        ),
        ("rescale_h0 NaN", format!("rescale_h0 = nan\n{base}"), vec!["scene-", ".toml", "rescale_h0 = NaN is out of range"]),
        ("rescale_h0 inf", format!("rescale_h0 = inf\n{base}"), vec!["rescale_h0 = inf is out of range"]),
        ("rescale_h0 negative", format!("rescale_h0 = -1.0\n{base}"), vec!["rescale_h0 = -1 is out of range"]),
        (
            "T1 threshold 1e308",
            disorder.replace("threshold = 0.01", "threshold = 1e308"),
            vec!["t1.threshold = 1e308 is out of range", "at most 0.5"],
        ),
        (
            "T1 threshold 1e308 in a stage",
            disorder.replace(
                "[[stages]]\nintegrator = { kind = \"euler\", dt = 1e-3, time = 1.0 }\n",
                "[[stages]]\nintegrator = { kind = \"euler\", dt = 1e-3, time = 1.0 }\nt1 = { threshold = 1e308, t4 = 0.02, split = 0.001 }\n",
            ),
            vec!["t1.threshold = 1e308 is out of range"],
        ),
        ("qa0 1e308", base.replace("qa0 = 3.0", "qa0 = 1e308"), vec!["qa0 = 1e308 is out of range"]),
        (
            "junctions 2^63 - 1",
            format!(
                "{base}[protocol]\nkind = \"t1_barrier\"\njunctions = 9223372036854775807\nseed = 1\n\
                 relax = {{ kind = \"fire\", ftol = 1e-8 }}\n"
            ),
            vec!["protocol.junctions = 9.223372036854776e18 is out of range"],
        ),
        (
            "more junctions than the tissue has",
            format!(
                "{base}[protocol]\nkind = \"t1_barrier\"\njunctions = 1000\nseed = 1\n\
                 relax = {{ kind = \"fire\", ftol = 1e-8 }}\n"
            ),
            vec!["protocol.junctions = 1000 is out of range", "the tissue's number of junctions"],
        ),
        (
            "stage halvings 99",
            disorder.replace("time = 1.0 }\n", "time = 1.0 }\nhalvings = 99\n"),
            vec!["stages.halvings = 99 is out of range"],
        ),
    ];
    texts
        .into_iter()
        .enumerate()
        .map(|(k, (name, text, says))| {
            let path = dir.join(format!("scene-{k}.toml"));
            std::fs::write(&path, text).unwrap();
            case(format!("scene: {name}"), &format!("run {} --cache {{dir}}/scene-cache", path.display()), 1, &says)
        })
        .collect()
}

/// Plan lines and SLURM options.
fn cluster_cases(dir: &Path) -> Vec<Case> {
    let plan = dir.join("plan.txt");
    let out = Command::new(env!("CARGO_BIN_EXE_monolayer"))
        .args(["plan", "fig2", "--preset", "smoke", "--cache"])
        .arg(dir.join("plan-cache"))
        .arg("-o")
        .arg(&plan)
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let text = std::fs::read_to_string(&plan).unwrap();
    // A hand-edited line: a parameter changed, the key kept.
    let edited = dir.join("edited.txt");
    std::fs::write(&edited, text.replacen("\"qa0\":3.0", "\"qa0\":3.1", 1)).unwrap();
    assert_ne!(std::fs::read_to_string(&edited).unwrap(), text, "the edit must change the plan");
    let garbage = dir.join("garbage.txt");
    std::fs::write(&garbage, "0\trun\tnot a line\n").unwrap();
    let (p, e, g) = (plan.display(), edited.display(), garbage.display());
    let slurm = |opts: &str| format!("slurm fig2 --preset smoke --cache {{dir}}/plan-cache --dir {{out}} {opts}");
    vec![
        case("plan line out of range", &format!("run --plan {p} --index 999"), 1, &["999"]),
        case("plan line edited by hand", &format!("run --plan {e} --index 0"), 1, &["does not match its key"]),
        case("plan line that is not one", &format!("run --plan {g} --index 0"), 1, &["plan line 0", "expected level"]),
        case("plan without index", &format!("run --plan {p}"), 2, &["--index"]),
        case("slurm: partition with a command", &slurm("--partition p$(id)"), 1, &["--partition"]),
        case("slurm: account with a semicolon", &slurm("--account a;b"), 1, &["--account \"a;b\""]),
        case("slurm: bad time", &slurm("--time soon"), 1, &["--time \"soon\""]),
        case("slurm: bad memory", &slurm("--mem lots"), 1, &["--mem \"lots\""]),
        case("slurm: sbatch option with a command", &slurm("--sbatch=--qos=$(id)"), 1, &["--sbatch"]),
        case("slurm: max-parallel 0", &slurm("--max-parallel 0"), 1, &["--max-parallel = 0 is out of range"]),
        case("slurm: max-array 0", &slurm("--max-array 0"), 1, &["--max-array = 0 is out of range"]),
        case("slurm: negative safety", &slurm("--safety -1"), 1, &["--safety = -1 is out of range"]),
        case("slurm: safety 1e308", &slurm("--safety 1e308"), 1, &["--safety = 1e308 is out of range", "1 to 100"]),
        case("slurm: a task longer than a year", &slurm("--seconds-per-work 1e300"), 1, &["above 365 days", "--time"]),
        case("slurm: time of colons", &slurm("--time ::::"), 1, &["--time \"::::\""]),
        case("slurm: time 0", &slurm("--time 0"), 1, &["--time \"0\"", "from one minute"]),
        case(
            "slurm: memory beyond u64",
            &slurm("--mem 99999999999999999999999T"),
            1,
            &["--mem \"99999999999999999999999T\""],
        ),
        case("slurm: sbatch option without a name", &slurm("--sbatch=--"), 1, &["--sbatch \"--\""]),
        case(
            "slurm: dir is a file",
            &format!("slurm fig2 --preset smoke --cache {{dir}}/plan-cache --dir {}", plan.display()),
            1,
            &["--dir", "it is a file, not a folder"],
        ),
        case(
            "slurm: negative seconds per work",
            &slurm("--seconds-per-work -1"),
            1,
            &["--seconds-per-work = -1 is out of range"],
        ),
    ]
}

#[test]
fn every_bad_input_is_refused_clearly_and_writes_nothing() {
    let root = dir();
    let mut cases = state_cases(&root);
    cases.extend(cli_cases(&root));
    cases.extend(scene_cases(&root));
    cases.extend(cluster_cases(&root));
    // Paths a shell would split: a line break in a cache path, a blank in a SLURM folder.
    cases.push(Case {
        name: "plan: a line break in the cache path".into(),
        args: ["plan", "fig2", "--preset", "smoke", "--cache", "{dir}/a\nb", "-o", "{out}"].map(String::from).to_vec(),
        status: 1,
        says: vec!["a path with a line break"],
    });
    cases.push(Case {
        name: "slurm: a blank in --dir".into(),
        args: ["slurm", "fig2", "--preset", "smoke", "--cache", "{dir}/c", "--dir", "{dir}/out dir"]
            .map(String::from)
            .to_vec(),
        status: 1,
        says: vec!["a path with a blank cannot go into an #SBATCH line"],
    });
    assert!(cases.len() >= 120, "{} cases", cases.len());
    let mut failures = Vec::new();
    for (k, c) in cases.iter().enumerate() {
        let case_dir = root.join(format!("case-{k}"));
        std::fs::create_dir_all(&case_dir).unwrap();
        let out = case_dir.join("out");
        let args: Vec<String> = c
            .args
            .iter()
            .map(|a| a.replace("{out}", &out.display().to_string()).replace("{dir}", &case_dir.display().to_string()))
            .collect();
        let run = Command::new(env!("CARGO_BIN_EXE_monolayer"))
            .args(&args)
            .current_dir(&case_dir)
            .env("RUST_BACKTRACE", "0")
            .output()
            .unwrap();
        let stderr = String::from_utf8_lossy(&run.stderr);
        let mut wrong = Vec::new();
        if run.status.code() != Some(c.status) {
            wrong.push(format!("exit status {:?}, expected {}", run.status.code(), c.status));
        }
        if stderr.contains("panicked") || stderr.contains("RUST_BACKTRACE") {
            wrong.push("panicked".into());
        }
        for s in &c.says {
            if !stderr.contains(s) {
                wrong.push(format!("message lacks {s:?}"));
            }
        }
        let written: Vec<String> = std::fs::read_dir(&case_dir)
            .unwrap()
            .flatten()
            .map(|e| e.file_name().to_string_lossy().into_owned())
            .filter(|n| n.starts_with("out"))
            .collect();
        if !written.is_empty() {
            wrong.push(format!("wrote {written:?}"));
        }
        if !wrong.is_empty() {
            failures.push(format!(
                "{}: {}\n    monolayer {}\n    {}",
                c.name,
                wrong.join("; "),
                args.join(" "),
                stderr.trim()
            ));
        }
    }
    assert!(failures.is_empty(), "{} of {} cases failed:\n{}", failures.len(), cases.len(), failures.join("\n"));
}

/// A state file with a UTF-8 byte-order mark (as some editors write) is read as the same state.
#[test]
fn a_state_file_with_a_byte_order_mark_is_read() {
    let root = dir();
    let valid = root.join("valid.json");
    valid_state(&root);
    let bom = root.join("bom.json");
    let mut bytes = "\u{feff}".as_bytes().to_vec();
    bytes.extend(std::fs::read(&valid).unwrap());
    std::fs::write(&bom, bytes).unwrap();
    let energy = |p: &Path| {
        let out = Command::new(env!("CARGO_BIN_EXE_monolayer")).arg("energy").arg(p).output().unwrap();
        assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
        String::from_utf8(out.stdout).unwrap()
    };
    assert_eq!(energy(&bom), energy(&valid));
}
