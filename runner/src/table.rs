//! Sets of seeded runs in parallel with progress, their tables and their files.

use std::io::Write;
use std::path::Path;
use std::sync::atomic::{AtomicU64, Ordering};

use experiment::stats::{Summary, summarize};
use experiment::{ExperimentConfig, RunResult};
use indicatif::{ProgressBar, ProgressStyle};
use learners::Algorithm;
use rayon::prelude::*;
use serde::Serialize;

/// The rows of Table I for `base`'s algorithm: λ = 0 and `base`'s λ for the network learners
/// (ADHDP and ADHDP(λ), HDP and HDP(λ)), one row for model_lqr, which has no trace.
pub fn rows(base: &ExperimentConfig) -> Vec<(String, ExperimentConfig)> {
    let (plain, traced) = match base.learner.algorithm {
        Algorithm::ModelLqr => return vec![("model_lqr".into(), base.clone())],
        Algorithm::Adhdp => ("ADHDP", "ADHDP(λ)"),
        Algorithm::Hdp => ("HDP", "HDP(λ)"),
    };
    let mut lambda_zero = base.clone();
    lambda_zero.learner.lambda = 0.0;
    vec![(plain.into(), lambda_zero), (traced.into(), base.clone())]
}

/// One configuration and the runs made with it.
#[derive(Clone, Debug, Serialize)]
pub struct Cell {
    pub name: String,
    pub config: ExperimentConfig,
    pub summary: Summary,
    pub runs: Vec<RunResult>,
}

/// Plays `seeds` for every named configuration, all runs in one parallel pool, with one progress
/// bar over all of them.
pub fn play(cells: Vec<(String, ExperimentConfig)>, seeds: &[u64], quiet: bool) -> Result<Vec<Cell>, String> {
    let jobs: Vec<(usize, u64)> = (0..cells.len()).flat_map(|c| seeds.iter().map(move |&s| (c, s))).collect();
    let bar = if quiet { ProgressBar::hidden() } else { ProgressBar::new(jobs.len() as u64) };
    bar.set_style(
        ProgressStyle::with_template("{elapsed_precise} [{bar:40}] {pos}/{len} runs, {msg}, ETA {eta}")
            .expect("valid template")
            .progress_chars("=> "),
    );
    let successes = AtomicU64::new(0);
    bar.set_message("0 successes");
    let results: Result<Vec<(usize, RunResult)>, String> = jobs
        .par_iter()
        .map(|&(c, seed)| {
            let r = experiment::run(&cells[c].1, seed)?;
            if r.success {
                let n = successes.fetch_add(1, Ordering::Relaxed) + 1;
                bar.set_message(format!("{n} successes"));
            }
            bar.inc(1);
            Ok((c, r))
        })
        .collect();
    bar.finish_and_clear();
    let results = results?;
    Ok(cells
        .into_iter()
        .enumerate()
        .map(|(i, (name, config))| {
            let runs: Vec<RunResult> = results.iter().filter(|(c, _)| *c == i).map(|(_, r)| r.clone()).collect();
            Cell { name, config, summary: summarize(&runs), runs }
        })
        .collect())
}

fn percent(x: f64) -> String {
    format!("{:.0} %", 100.0 * x)
}

fn trials(s: &Summary) -> String {
    match (s.trials_mean, s.trials_sd) {
        (Some(m), Some(sd)) => format!("{m:.1} ± {sd:.1}"),
        (Some(m), None) => format!("{m:.1}"),
        _ => "–".into(),
    }
}

/// The table as Markdown rows (also printed to the terminal), then the published rows of the
/// system that no cell played (the paper's Table I beside model_lqr or HDP).
pub fn markdown(cells: &[Cell]) -> String {
    let mut s = String::from(
        "| configuration | success | 95 % CI (Wilson) | trials to success (mean ± sd) | divergences | re-inits | published success | published trials |\n|---|---|---|---|---|---|---|---|\n",
    );
    for c in cells {
        let m = &c.summary;
        let (ps, pt) = experiment::published(c.config.system, &c.name).unwrap_or_default();
        s += &format!(
            "| {} | {} ({}/{}) | [{}, {}] | {} | {} | {} | {ps} | {pt} |\n",
            c.name,
            percent(m.success_rate),
            m.successes,
            m.runs,
            percent(m.success_ci95.0),
            percent(m.success_ci95.1),
            trials(m),
            m.divergences,
            m.reinitializations
        );
    }
    if let Some(system) = cells.first().map(|c| c.config.system) {
        for (name, source, success, trials) in experiment::published_rows(system) {
            if !cells.iter().any(|c| c.name == name) {
                s += &format!("| {name} ({source}) | | | | | | {success} | {trials} |\n");
            }
        }
    }
    s
}

#[derive(Serialize)]
struct Output<'a> {
    title: &'a str,
    seeds: &'a [u64],
    options: Vec<String>,
    cells: &'a [Cell],
}

/// Writes `<out>/<stem>.json`, `<stem>.csv` and `<stem>.md`.
pub fn write(
    out: &Path,
    stem: &str,
    title: &str,
    seeds: &[u64],
    options: Vec<String>,
    cells: &[Cell],
) -> Result<Vec<String>, String> {
    std::fs::create_dir_all(out).map_err(|e| format!("cannot create {}: {e}", out.display()))?;
    let io = |e: std::io::Error| format!("writing results to {}: {e}", out.display());
    let json = out.join(format!("{stem}.json"));
    let doc = Output { title, seeds, options: options.clone(), cells };
    std::fs::write(&json, serde_json::to_string_pretty(&doc).expect("results serialize")).map_err(io)?;
    let csv = out.join(format!("{stem}.csv"));
    let mut f = std::fs::File::create(&csv).map_err(io)?;
    writeln!(f, "configuration,seed,success,trials,steps,divergences,reinitializations,trial_lengths").map_err(io)?;
    for c in cells {
        for r in &c.runs {
            let lengths: Vec<String> = r.trial_lengths.iter().map(|n| n.to_string()).collect();
            writeln!(
                f,
                "\"{}\",{},{},{},{},{},{},{}",
                c.name,
                r.seed,
                r.success,
                r.trials,
                r.steps,
                r.divergences,
                r.reinitializations,
                lengths.join(";")
            )
            .map_err(io)?;
        }
    }
    let md = out.join(format!("{stem}.md"));
    let text = format!(
        "# {title}\n\nSeeds {}–{}.\n\n{}\nOptions: `{}`\n",
        seeds.first().unwrap_or(&0),
        seeds.last().unwrap_or(&0),
        markdown(cells),
        options.join("` `")
    );
    std::fs::write(&md, text).map_err(io)?;
    Ok([json, csv, md].iter().map(|p| p.display().to_string()).collect())
}
