//! SLURM job arrays for a [`Plan`]: an sbatch script that runs one plan line per array task, and
//! a submission script that submits the plan level by level, each level's arrays starting only
//! after the previous level's succeeded (`--dependency=afterok`), then the assembly of the figures
//! from the cache (`monolayer figure … --cache-only`). SLURM does all the scheduling; the suite
//! only writes the scripts.
//!
//! Per-task time is the largest estimate among the array's jobs: work (cell-evaluations, see
//! [`crate::plan::Job::work`]) × seconds per cell-evaluation (calibrated from the cache's recorded
//! wall times, or [`crate::plan::DEFAULT_SECONDS_PER_WORK`]) × a safety factor, plus a fixed
//! margin for start-up, rounded up to whole minutes. Every value can be overridden.

use crate::plan::Plan;
use anyhow::{bail, Result};
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// What the generated scripts ask SLURM for.
#[derive(Clone, Debug)]
pub struct SlurmOptions {
    /// At most this many tasks of one array run at once (`%MAX`).
    pub max_parallel: usize,
    /// Largest number of tasks per array (SLURM's `MaxArraySize` is 1001 by default); longer
    /// levels are split into several arrays.
    pub max_array: usize,
    /// Wall time per task (`--time`), overriding the estimate.
    pub time: Option<String>,
    /// Memory per task (`--mem`).
    pub mem: String,
    /// Safety factor on the estimated time.
    pub safety: f64,
    /// Seconds per cell-evaluation used by the estimate.
    pub seconds_per_work: f64,
    /// Partition (`--partition`), if any.
    pub partition: Option<String>,
    /// Account (`--account`), if any.
    pub account: Option<String>,
    /// Further `#SBATCH` options, verbatim (e.g. `--qos=short`).
    pub extra: Vec<String>,
    /// The `monolayer` binary the tasks run (absolute).
    pub binary: PathBuf,
    /// The cache folder on the shared filesystem (absolute).
    pub cache: PathBuf,
    /// Where the figures are assembled (absolute).
    pub figures_out: PathBuf,
    /// Working directory of the tasks (absolute).
    pub workdir: PathBuf,
}

impl SlurmOptions {
    /// Checks the options, naming the field.
    pub fn validate(&self) -> Result<()> {
        if self.max_parallel == 0 {
            bail!("--max-parallel = 0 is out of range: allowed >= 1");
        }
        if self.max_array == 0 {
            bail!("--max-array = 0 is out of range: allowed >= 1");
        }
        if !(self.safety.is_finite() && (1.0..=MAX_SAFETY).contains(&self.safety)) {
            bail!("--safety = {} is out of range: allowed 1 to {MAX_SAFETY}", crate::error::shown(self.safety));
        }
        if !(self.seconds_per_work.is_finite() && self.seconds_per_work > 0.0) {
            bail!("--seconds-per-work = {} is out of range: allowed > 0", crate::error::shown(self.seconds_per_work));
        }
        for (name, p) in [("--binary", &self.binary), ("--cache", &self.cache), ("--output", &self.figures_out)] {
            if !p.is_absolute() {
                bail!("{name} {} must be an absolute path (tasks run on other nodes)", p.display());
            }
        }
        for (name, p) in [
            ("--binary", &self.binary),
            ("--cache", &self.cache),
            ("--output", &self.figures_out),
            ("the working directory", &self.workdir),
        ] {
            if p.to_string_lossy().contains(['\n', '\r']) {
                bail!("{name} {:?}: a path with a line break cannot go into a SLURM script", p.display());
            }
        }
        if let Some(t) = &self.time {
            if slurm_minutes(t).is_none_or(|m| m == 0 || m > MAX_TASK_MINUTES) {
                bail!(
                    "--time {t:?}: allowed a SLURM time MM, MM:SS, HH:MM:SS, D-HH, D-HH:MM or D-HH:MM:SS from one \
                     minute to 365 days"
                );
            }
        }
        // Everything below goes into #SBATCH lines and the submission script: SLURM's own syntax
        // only, so that no value can add a line or run a command at submission.
        if slurm_megabytes(&self.mem).is_none_or(|mb| mb == 0 || mb > MAX_MEM_MEGABYTES) {
            bail!(
                "--mem {:?}: allowed a whole number with an optional unit K, M, G or T (e.g. 500M, 1G), from 1M to \
                 1024T",
                self.mem
            );
        }
        for (name, v) in [("--partition", &self.partition), ("--account", &self.account)] {
            if let Some(v) = v {
                if v.is_empty() || !v.chars().all(|c| c.is_ascii_alphanumeric() || "_.-,".contains(c)) {
                    bail!("{name} {v:?}: allowed SLURM names of letters, digits and _ . - (a comma between several)");
                }
            }
        }
        for e in &self.extra {
            let allowed = |c: char| c.is_ascii_alphanumeric() || "-_=.,:/@%+".contains(c);
            let name = e.strip_prefix("--").map(|r| r.split('=').next().unwrap_or(""));
            let named = name.is_some_and(|n| n.starts_with(|c: char| c.is_ascii_alphabetic()));
            if !named || !e.chars().all(allowed) {
                bail!(
                    "--sbatch {e:?}: allowed one sbatch option --NAME or --NAME=VALUE of letters, digits and - _ = . , : / @ % + \
                     (no spaces, quotes, newlines or shell characters)"
                );
            }
        }
        Ok(())
    }
}

/// The largest `--safety` factor: a task's time limit is its estimate times this at most.
pub const MAX_SAFETY: f64 = 100.0;

/// The longest time limit a task may be given: 365 days, in minutes.
pub const MAX_TASK_MINUTES: u64 = 365 * 24 * 60;

/// The largest `--mem`: 1024 T, in megabytes.
pub const MAX_MEM_MEGABYTES: u64 = 1024 * 1024 * 1024;

/// A SLURM time limit (`MM`, `MM:SS`, `HH:MM:SS`, `D-HH`, `D-HH:MM`, `D-HH:MM:SS`) in minutes,
/// rounded up; `None` if it is none of these.
pub fn slurm_minutes(t: &str) -> Option<u64> {
    let number = |p: &str| {
        (!p.is_empty() && p.len() <= 9 && p.bytes().all(|b| b.is_ascii_digit()))
            .then(|| p.parse::<u64>().ok())
            .flatten()
    };
    let (days, rest) = match t.split_once('-') {
        Some((d, r)) => (Some(number(d)?), r),
        None => (None, t),
    };
    let parts: Vec<u64> = rest.split(':').map(number).collect::<Option<_>>()?;
    let seconds = match (days, parts.as_slice()) {
        (None, [m]) => m * 60,
        (None, [m, s]) => m * 60 + s,
        (None, [h, m, s]) => h * 3600 + m * 60 + s,
        (Some(d), [h]) => d * 86400 + h * 3600,
        (Some(d), [h, m]) => d * 86400 + h * 3600 + m * 60,
        (Some(d), [h, m, s]) => d * 86400 + h * 3600 + m * 60 + s,
        _ => return None,
    };
    Some(seconds.div_ceil(60))
}

/// A SLURM memory size (a whole number, with an optional unit K, M, G or T; M without one) in
/// megabytes, rounded up; `None` if it is not one or overflows.
pub fn slurm_megabytes(mem: &str) -> Option<u64> {
    let (digits, unit) = match mem.char_indices().last()? {
        (k, c) if c.is_ascii_alphabetic() => (&mem[..k], c),
        _ => (mem, 'M'),
    };
    if digits.is_empty() || !digits.bytes().all(|b| b.is_ascii_digit()) {
        return None;
    }
    let n: u64 = digits.parse().ok()?;
    match unit {
        'K' => Some(n.div_ceil(1024)),
        'M' => Some(n),
        'G' => n.checked_mul(1024),
        'T' => n.checked_mul(1024 * 1024),
        _ => None,
    }
}

/// Fixed per-task margin on top of the scaled estimate (start-up, cache reads, file system).
pub const MARGIN_SECONDS: f64 = 120.0;

/// A time in seconds as SLURM's `D-HH:MM:SS`, rounded up to whole minutes.
pub fn slurm_time(seconds: f64) -> String {
    let minutes = (seconds / 60.0).ceil().max(1.0) as u64;
    let (d, h, m) = (minutes / 1440, (minutes / 60) % 24, minutes % 60);
    if d > 0 {
        format!("{d}-{h:02}:{m:02}:00")
    } else {
        format!("{h:02}:{m:02}:00")
    }
}

/// One array of the submission: a slice of one level of the plan.
#[derive(Clone, Debug, PartialEq)]
pub struct ArrayChunk {
    /// The level.
    pub level: u32,
    /// First plan line (the task offset).
    pub offset: usize,
    /// Number of tasks.
    pub tasks: usize,
    /// Wall time per task.
    pub time: String,
}

/// Wall time per task for jobs of the given largest work: the override, or the estimate.
fn task_time(max_work: f64, o: &SlurmOptions) -> String {
    o.time.clone().unwrap_or_else(|| slurm_time(max_work * o.seconds_per_work * o.safety + MARGIN_SECONDS))
}

/// Largest work among plan lines.
fn max_work(lines: &[crate::plan::PlanLine]) -> f64 {
    lines.iter().map(|l| l.work()).fold(0.0, f64::max)
}

/// Splits a plan into arrays: by level, at most `max_array` tasks each, with the time per task.
pub fn chunks(plan: &Plan, o: &SlurmOptions) -> Vec<ArrayChunk> {
    let mut out = Vec::new();
    for (level, range) in plan.levels() {
        let mut start = range.start;
        while start < range.end {
            let end = (start + o.max_array).min(range.end);
            let time = task_time(max_work(&plan.lines[start..end]), o);
            out.push(ArrayChunk { level, offset: start, tasks: end - start, time });
            start = end;
        }
    }
    out
}

/// Paths written by [`write_scripts`].
#[derive(Clone, Debug)]
pub struct SlurmFiles {
    /// The plan.
    pub plan: PathBuf,
    /// The array script (one plan line per task).
    pub sbatch: PathBuf,
    /// The submission script (levels in order, then assembly).
    pub submit: PathBuf,
    /// The command that assembles the figures once every task has finished.
    pub assemble: String,
    /// The arrays.
    pub chunks: Vec<ArrayChunk>,
}

fn quote(p: &Path) -> String {
    let s = p.display().to_string();
    if s.chars().all(|c| c.is_ascii_alphanumeric() || "/._-+=:,".contains(c)) {
        s
    } else {
        format!("'{}'", s.replace('\'', "'\\''"))
    }
}

/// What the assembly job builds once every task has finished.
#[derive(Clone, Debug, Default)]
pub struct Assembly {
    /// Figure ids and groups (`monolayer figure … --cache-only`).
    pub figures: Vec<String>,
    /// The claims report (`monolayer claims … --cache-only`).
    pub claims: bool,
    /// Scene files, sweeps included (`monolayer run … --table DIR/table.csv`: one table of them).
    pub scene_files: Vec<PathBuf>,
}

/// Writes `DIR/plan.txt`, `DIR/array.sbatch` and `DIR/submit.sh` (atomically, each) for the plan
/// of `targets` at `preset`; `comments` are the plan's provenance lines.
pub fn write_scripts(
    dir: &Path,
    plan: &Plan,
    comments: &[String],
    targets: &Assembly,
    preset: &str,
    o: &SlurmOptions,
) -> Result<SlurmFiles> {
    o.validate()?;
    if o.time.is_none() {
        let seconds = max_work(&plan.lines) * o.seconds_per_work * o.safety + MARGIN_SECONDS;
        if seconds.is_nan() || seconds / 60.0 > MAX_TASK_MINUTES as f64 {
            bail!(
                "the longest task's time limit would be {seconds:.3e} s (estimate x --safety {}), above 365 days: \
                 lower --safety or --seconds-per-work, or give --time",
                o.safety
            );
        }
    }
    let dir = std::path::absolute(dir)?;
    if dir.to_string_lossy().contains(['\n', '\r']) {
        bail!("--dir {:?}: a path with a line break cannot go into a SLURM script", dir.display());
    }
    // #SBATCH lines are not shell: sbatch takes their values unquoted, up to the first blank.
    for (name, p) in [("--dir", &dir), ("the working directory", &o.workdir)] {
        if p.to_string_lossy().contains(char::is_whitespace) {
            bail!("{name} {:?}: a path with a blank cannot go into an #SBATCH line; use one without", p.display());
        }
    }
    let (plan_path, sbatch, submit) = (dir.join("plan.txt"), dir.join("array.sbatch"), dir.join("submit.sh"));
    let logs = dir.join("logs");
    std::fs::create_dir_all(&logs)?;
    crate::io_util::write_atomic(&plan_path, plan.to_text(comments).as_bytes())?;
    let chunks = chunks(plan, o);
    let assemble = assembly_command(&dir, targets, preset, o);
    crate::io_util::write_atomic(&sbatch, array_script(plan, comments, &plan_path, &logs, o).as_bytes())?;
    let u = submit_script(comments, &chunks, &sbatch, &logs, &assemble, o);
    crate::io_util::write_atomic(&submit, u.as_bytes())?;
    #[cfg(unix)]
    {
        use std::os::unix::fs::PermissionsExt;
        for p in [&sbatch, &submit] {
            std::fs::set_permissions(p, std::fs::Permissions::from_mode(0o755))?;
        }
    }
    Ok(SlurmFiles { plan: plan_path, sbatch, submit, assemble, chunks })
}

/// The assembly that runs after the array: the figures and the claims report from the cache,
/// and one table of the scene files' runs.
fn assembly_command(dir: &Path, targets: &Assembly, preset: &str, o: &SlurmOptions) -> String {
    let mut steps = Vec::new();
    if !targets.figures.is_empty() {
        steps.push(format!(
            "{} figure {} --preset {preset} --cache {} -o {} --cache-only",
            quote(&o.binary),
            targets.figures.join(" "),
            quote(&o.cache),
            quote(&o.figures_out)
        ));
    }
    if targets.claims {
        steps.push(format!(
            "{} claims --preset {preset} --cache {} -o {} --cache-only",
            quote(&o.binary),
            quote(&o.cache),
            quote(&o.figures_out)
        ));
    }
    if !targets.scene_files.is_empty() {
        let files: Vec<String> =
            targets.scene_files.iter().map(|f| quote(&std::path::absolute(f).unwrap_or_else(|_| f.clone()))).collect();
        steps.push(format!(
            "{} run {} --cache {} --table {}",
            quote(&o.binary),
            files.join(" "),
            quote(&o.cache),
            quote(&dir.join("table.csv"))
        ));
    }
    steps.join(" && ")
}

/// The array script: one plan line per task. Its own `#SBATCH --array` covers the whole plan, so
/// `sbatch array.sbatch` alone is correct too (a task computes a missing dependency itself), only
/// less efficient than submit.sh when the plan has several levels.
fn array_script(plan: &Plan, comments: &[String], plan_path: &Path, logs: &Path, o: &SlurmOptions) -> String {
    let mut s = String::from("#!/bin/bash\n");
    for c in comments {
        let _ = writeln!(s, "# {c}");
    }
    let _ =
        writeln!(s, "# One plan line per array task. Submit with submit.sh (levels in order), or alone with sbatch.");
    let _ = writeln!(s, "#SBATCH --job-name=monolayer");
    if !plan.is_empty() {
        let _ = writeln!(s, "#SBATCH --array=0-{}%{}", plan.len() - 1, o.max_parallel);
    }
    let _ = writeln!(s, "#SBATCH --time={}", task_time(max_work(&plan.lines), o));
    let _ = writeln!(s, "#SBATCH --mem={}", o.mem);
    let _ = writeln!(s, "#SBATCH --ntasks=1");
    let _ = writeln!(s, "#SBATCH --cpus-per-task=1");
    let _ = writeln!(s, "#SBATCH --output={}/%A_%a.out", logs.display());
    let _ = writeln!(s, "#SBATCH --chdir={}", o.workdir.display());
    if let Some(p) = &o.partition {
        let _ = writeln!(s, "#SBATCH --partition={p}");
    }
    if let Some(a) = &o.account {
        let _ = writeln!(s, "#SBATCH --account={a}");
    }
    for e in &o.extra {
        let _ = writeln!(s, "#SBATCH {e}");
    }
    let _ = writeln!(s, "set -euo pipefail");
    let _ = writeln!(s, "index=$(( ${{MONOLAYER_PLAN_OFFSET:-0}} + SLURM_ARRAY_TASK_ID ))");
    let _ = writeln!(
        s,
        "exec {} run --plan {} --index \"$index\" --cache {}",
        quote(&o.binary),
        quote(plan_path),
        quote(&o.cache)
    );
    s
}

/// The submission script: the plan's levels in order, each after the previous one succeeded,
/// then the assembly.
fn submit_script(
    comments: &[String],
    chunks: &[ArrayChunk],
    sbatch: &Path,
    logs: &Path,
    assemble: &str,
    o: &SlurmOptions,
) -> String {
    let mut u = String::from("#!/bin/bash\n");
    for c in comments {
        let _ = writeln!(u, "# {c}");
    }
    let _ = writeln!(u, "# Submits the plan level by level (each level after the previous one succeeded), then the");
    let _ = writeln!(u, "# assembly of the figures. Prints the job ids; the last one is the assembly.");
    let _ = writeln!(u, "set -euo pipefail");
    let _ = writeln!(u, "submit() {{ local id; id=$(sbatch --parsable \"$@\"); echo \"${{id%%;*}}\"; }}");
    let _ = writeln!(u, "after=\"\"");
    let mut level = None;
    for c in chunks {
        if level != Some(c.level) {
            if level.is_some() {
                let _ = writeln!(u, "after=\"$this\"");
            }
            let _ = writeln!(u, "this=\"\"");
            level = Some(c.level);
        }
        let _ =
            writeln!(u, "# level {}: plan lines {}-{}, {} per task", c.level, c.offset, c.offset + c.tasks - 1, c.time);
        let _ = writeln!(
            u,
            "id=$(submit --array=0-{}%{} --time={} --export=ALL,MONOLAYER_PLAN_OFFSET={} ${{after:+--dependency=afterok:$after --kill-on-invalid-dep=yes}} {})",
            c.tasks - 1,
            o.max_parallel,
            c.time,
            c.offset,
            quote(sbatch)
        );
        let _ = writeln!(u, "echo \"level {} lines {}-{}: job $id\"", c.level, c.offset, c.offset + c.tasks - 1);
        let _ = writeln!(u, "this=\"${{this:+$this:}}$id\"");
    }
    if level.is_some() {
        let _ = writeln!(u, "after=\"$this\"");
    }
    let mut opts = format!(
        "--job-name=monolayer-assemble --time=00:30:00 --mem={} --output={}/assemble-%j.out --chdir={}",
        o.mem,
        quote(logs),
        quote(&o.workdir)
    );
    if let Some(p) = &o.partition {
        let _ = write!(opts, " --partition={p}");
    }
    if let Some(a) = &o.account {
        let _ = write!(opts, " --account={a}");
    }
    let _ = writeln!(
        u,
        "id=$(submit {opts} ${{after:+--dependency=afterok:$after --kill-on-invalid-dep=yes}} --wrap {})",
        shell_single(assemble)
    );
    let _ = writeln!(u, "echo \"assembly: job $id\"");
    u
}

fn shell_single(s: &str) -> String {
    format!("'{}'", s.replace('\'', "'\\''"))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn times_round_up_to_minutes() {
        assert_eq!(slurm_time(1.0), "00:01:00");
        assert_eq!(slurm_time(61.0), "00:02:00");
        assert_eq!(slurm_time(3600.0), "01:00:00");
        assert_eq!(slurm_time(90_000.0), "1-01:00:00");
    }
}
