//! `adhdp-run`: the paper's experiment in-process (no FMI), on the same crates as the FMUs.

/// `print!` to stdout that ends the process quietly (status 0) when the reader has gone, as in
/// `adhdp-run options | head`, where `print!` itself would panic; another write error ends it
/// with a message and status 1.
macro_rules! out {
    ($($arg:tt)*) => {{
        use std::io::Write as _;
        if let Err(e) = write!(std::io::stdout(), $($arg)*) {
            if e.kind() != std::io::ErrorKind::BrokenPipe {
                eprintln!("adhdp-run: writing to stdout: {e}");
                std::process::exit(1);
            }
            std::process::exit(0);
        }
    }};
}

/// [`out!`] with a newline, as `println!`.
macro_rules! outln {
    () => { out!("\n") };
    ($($arg:tt)*) => {{ out!($($arg)*); out!("\n"); }};
}

mod bench;
mod diagnose;
mod options;
mod table;

use std::path::PathBuf;

use clap::{Args, Parser, Subcommand};
use experiment::ExperimentConfig;

#[derive(Parser)]
#[command(
    name = "adhdp-run",
    version,
    about = "ADHDP(λ), HDP(λ) and model_lqr on the pendubot and the cart-pole: Table I, sweeps and benchmarks, in-process"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Args, Clone)]
struct Common {
    /// Runs per configuration (seeds first_seed .. first_seed + runs - 1).
    #[arg(long, default_value_t = 100)]
    runs: u64,
    /// First seed; run k uses seed first_seed + k for both the plant and the learner.
    #[arg(long, default_value_t = 0)]
    first_seed: u64,
    /// Parallel jobs (default: all cores).
    #[arg(long)]
    jobs: Option<usize>,
    /// A TOML file with [plant], [learner] and [protocol] tables.
    #[arg(long)]
    config: Option<PathBuf>,
    /// Override one option: key=value (repeatable); see `adhdp-run options`.
    #[arg(long = "set", value_name = "KEY=VALUE")]
    sets: Vec<String>,
    /// Directory for the JSON, CSV and Markdown results.
    #[arg(long, default_value = "results/native")]
    out: PathBuf,
    /// No progress bar.
    #[arg(long)]
    quiet: bool,
}

#[derive(Subcommand)]
enum Command {
    /// Table I: the algorithm at lambda = 0 and at its lambda (ADHDP and ADHDP(lambda), HDP and
    /// HDP(lambda); model_lqr alone) on the same seeds, beside the paper's figures.
    Table {
        #[command(flatten)]
        common: Common,
        /// lambda of the traced row (the plain row is always lambda = 0).
        #[arg(long)]
        lambda: Option<f64>,
    },
    /// The rows `table` plays for a configuration, as JSON: a list of {"name", "lambda"}.
    /// scripts/table1.py names its fmpy rows with it.
    Rows {
        #[arg(long)]
        config: Option<PathBuf>,
        #[arg(long = "set", value_name = "KEY=VALUE")]
        sets: Vec<String>,
        #[arg(long)]
        lambda: Option<f64>,
    },
    /// Writes a model_lqr weights file holding the exact linearization of the configured pendubot
    /// at upright, discretized by zero-order hold over step_size, and its discrete LQR for
    /// lqr_weights and lqr_r. With algorithm = model_lqr, learning = false and
    /// weights_file = that file, a run plays the exact bang-bang LQR.
    ExactLqr {
        #[arg(long)]
        config: Option<PathBuf>,
        #[arg(long = "set", value_name = "KEY=VALUE")]
        sets: Vec<String>,
        #[arg(long)]
        out: PathBuf,
    },
    /// A grid of option values: every combination of the --grid lists, each cell on the same seeds.
    Sweep {
        #[command(flatten)]
        common: Common,
        /// key=v1,v2,... (repeatable); a value list may not itself contain commas.
        #[arg(long = "grid", value_name = "KEY=V1,V2,...", required = true)]
        grids: Vec<String>,
    },
    /// The cells of a grid, every combination of the --grid lists (last list fastest), as JSON:
    /// a list of cells, each a list of [key, value] pairs with the values parsed as --set parses
    /// them. scripts/sweep.py and scripts/search.py expand their grids with it.
    Grid {
        #[arg(long = "grid", value_name = "KEY=V1,V2,...", required = true)]
        grids: Vec<String>,
    },
    /// One run; prints its result as JSON.
    Run {
        #[arg(long, default_value_t = 0)]
        seed: u64,
        #[arg(long)]
        config: Option<PathBuf>,
        #[arg(long = "set", value_name = "KEY=VALUE")]
        sets: Vec<String>,
    },
    /// Prints every option with its current value.
    Options {
        #[arg(long)]
        config: Option<PathBuf>,
        #[arg(long = "set", value_name = "KEY=VALUE")]
        sets: Vec<String>,
    },
    /// Records runs for scripts/diagnose: every step, the oracle's true advantage at sampled
    /// states, and the final actor on state-space slices; writes <out>/seed<k>.json.
    Diagnose {
        #[arg(long, value_delimiter = ',', default_value = "0")]
        seeds: Vec<u64>,
        #[arg(long)]
        config: Option<PathBuf>,
        #[arg(long = "set", value_name = "KEY=VALUE")]
        sets: Vec<String>,
        /// Run the oracle every this many steps (0: never).
        #[arg(long, default_value_t = 20)]
        oracle_every: u64,
        /// Longest oracle roll-out (steps).
        #[arg(long, default_value_t = 1000)]
        horizon: u64,
        #[arg(long, default_value = "results/diagnose")]
        out: PathBuf,
    },
    /// Measures the learner's speed; prints figures and writes <out>/bench.json.
    Bench {
        /// Closed-loop steps per algorithm.
        #[arg(long, default_value_t = 2_000_000)]
        steps: u64,
        /// Full runs per algorithm for the runs-per-second figure.
        #[arg(long, default_value_t = 8)]
        runs: u64,
        /// Runs per algorithm of the Table I workload (seeds 0 .. N-1, defaults).
        #[arg(long, default_value_t = 100)]
        workload_runs: u64,
        /// Measure only the Table I workload.
        #[arg(long)]
        workload_only: bool,
        #[arg(long, default_value = "results/native")]
        out: PathBuf,
    },
    /// A controller FMU for your own plant: writes <out>/<plant.name>Controller.fmu (FMI 2.0) and
    /// -fmi3.fmu from a plant interface file (docs/own-plant.md), with the library of the built
    /// ADHDPController FMUs in --from.
    Package {
        /// The plant interface file (TOML).
        interface: PathBuf,
        /// Where ADHDPController.fmu and ADHDPController-fmi3.fmu are.
        #[arg(long, default_value = "dist")]
        from: PathBuf,
        /// Where the packaged FMUs go.
        #[arg(long, default_value = "dist")]
        out: PathBuf,
        /// Write over files in --out that are not controllers this packager wrote.
        #[arg(long)]
        force: bool,
    },
    /// A plant interface file as the packager reads it, checked as the packager checks it, as
    /// JSON: every field with its value, defaults filled in (the failure input's name among them).
    /// The Python harness reads interface files through it.
    Interface {
        /// The plant interface file (TOML).
        interface: PathBuf,
    },
}

fn pool(jobs: Option<usize>) -> Result<(), String> {
    let mut b = rayon::ThreadPoolBuilder::new();
    if let Some(j) = jobs {
        b = b.num_threads(j.max(1));
    }
    b.build_global().map_err(|e| e.to_string())
}

fn seeds(c: &Common) -> Vec<u64> {
    (c.first_seed..c.first_seed + c.runs).collect()
}

fn describe(cfg: &ExperimentConfig) -> String {
    let d = options::differences(cfg);
    if d.is_empty() { "defaults".into() } else { d.join(" ") }
}

fn report(title: &str, c: &Common, stem: &str, base: &ExperimentConfig, cells: &[table::Cell]) -> Result<(), String> {
    let seeds = seeds(c);
    outln!("{title}");
    outln!(
        "{} runs per configuration, seeds {}..{}, at most {} trials, success = {} steps of {} s",
        c.runs,
        c.first_seed,
        c.first_seed + c.runs - 1,
        base.protocol.max_trials,
        base.protocol.success_steps,
        base.protocol.step_size
    );
    outln!();
    out!("{}", table::markdown(cells));
    outln!();
    outln!("options differing from the defaults: {}", describe(base));
    let files = table::write(&c.out, stem, title, &seeds, options::all(base), cells)?;
    outln!("wrote {}", files.join(", "));
    Ok(())
}

/// The configuration of a Table I run, with `--lambda` for its traced row.
fn table_base(
    config: Option<&std::path::Path>,
    sets: &[String],
    lambda: Option<f64>,
) -> Result<ExperimentConfig, String> {
    let mut base = options::load(config, sets)?;
    if let Some(l) = lambda {
        base.learner.lambda = l;
        base.validate()?;
    }
    Ok(base)
}

/// The model_lqr weights file of the configured pendubot's exact linearization and its LQR.
fn exact_lqr(cfg: &ExperimentConfig) -> Result<learners::WeightsFile, String> {
    if cfg.system != experiment::System::Pendubot {
        return Err("exact-lqr linearizes the pendubot; the configured system is another".into());
    }
    let (a, b) = cfg.plant.params.linearize_upright();
    let (ad, bd) = learners::lqr::zero_order_hold(&a, &b, cfg.protocol.step_size);
    let l = &cfg.learner.model_lqr;
    let (ad, bd) = (learners::lqr::dynamic(&ad), learners::lqr::dynamic(&bd));
    let q = nalgebra::DVector::from_column_slice(&l.q.0);
    let d = learners::lqr::dlqr(&ad, &bd, &q, l.r).map_err(|e| e.to_string())?;
    let learner = learners::LearnerConfig { algorithm: learners::Algorithm::ModelLqr, ..cfg.learner.clone() };
    Ok(learners::WeightsFile::from_design(&learner, learners::LinearDesign { a: ad, b: bd, x: d.x, k: d.k }))
}

fn main_result() -> Result<(), String> {
    match Cli::parse().command {
        Command::Table { common, lambda } => {
            pool(common.jobs)?;
            let base = table_base(common.config.as_deref(), &common.sets, lambda)?;
            let rows = table::rows(&base);
            let names: Vec<String> = rows.iter().map(|(name, _)| name.clone()).collect();
            let cells = table::play(rows, &seeds(&common), common.quiet)?;
            let system = match base.system {
                experiment::System::Pendubot => "the pendubot",
                experiment::System::Cartpole => "the cart-pole",
            };
            let traced = if names.len() > 1 { format!(" (λ = {})", base.learner.lambda) } else { String::new() };
            let title = format!("Table I, native runner: {}{traced} on {system}", names.join(" vs "));
            report(&title, &common, "table1", &base, &cells)
        }
        Command::Rows { config, sets, lambda } => {
            let base = table_base(config.as_deref(), &sets, lambda)?;
            let rows: Vec<serde_json::Value> = table::rows(&base)
                .into_iter()
                .map(|(name, cfg)| serde_json::json!({"name": name, "lambda": cfg.learner.lambda}))
                .collect();
            outln!("{}", serde_json::Value::Array(rows));
            Ok(())
        }
        Command::ExactLqr { config, sets, out } => {
            let cfg = options::load(config.as_deref(), &sets)?;
            let file = exact_lqr(&cfg)?;
            file.save(&out).map_err(|e| e.to_string())?;
            let k = &file.linear_model.as_ref().and_then(|m| m.design.as_ref()).expect("a design").k;
            outln!("exact bang-bang LQR: K = {k:?}; wrote {}", out.display());
            Ok(())
        }
        Command::Sweep { common, grids } => {
            pool(common.jobs)?;
            let base = options::load(common.config.as_deref(), &common.sets)?;
            let mut cells = Vec::new();
            for combo in options::grid(&grids)? {
                let combo: Vec<String> = combo.iter().map(|(k, v)| format!("{k}={v}")).collect();
                let sets: Vec<String> = common.sets.iter().cloned().chain(combo.iter().cloned()).collect();
                cells.push((combo.join(" "), options::load(common.config.as_deref(), &sets)?));
            }
            let played = table::play(cells, &seeds(&common), common.quiet)?;
            report("Sweep, native runner", &common, "sweep", &base, &played)
        }
        Command::Grid { grids } => {
            let cells: Vec<Vec<(String, serde_json::Value)>> = options::grid(&grids)?
                .into_iter()
                .map(|c| c.into_iter().map(|(k, v)| (k, options::parse_value(&v))).collect())
                .collect();
            outln!("{}", serde_json::to_string(&cells).expect("serializes"));
            Ok(())
        }
        Command::Run { seed, config, sets } => {
            let cfg = options::load(config.as_deref(), &sets)?;
            let result = experiment::run(&cfg, seed)?;
            outln!("{}", serde_json::to_string(&result).expect("serializes"));
            Ok(())
        }
        Command::Options { config, sets } => {
            let cfg = options::load(config.as_deref(), &sets)?;
            for line in options::all(&cfg) {
                outln!("{line}");
            }
            Ok(())
        }
        Command::Diagnose { seeds, config, sets, oracle_every, horizon, out } => {
            let cfg = options::load(config.as_deref(), &sets)?;
            std::fs::create_dir_all(&out).map_err(|e| e.to_string())?;
            for seed in seeds {
                let rec = diagnose::record(&cfg, seed, oracle_every, horizon)?;
                let path = out.join(format!("seed{seed}.json"));
                std::fs::write(&path, serde_json::to_string(&rec).expect("serializes")).map_err(|e| e.to_string())?;
                outln!(
                    "seed {seed}: {} trials, success {}, {} oracle samples; wrote {}",
                    rec.trial_lengths.len(),
                    rec.success,
                    rec.oracle.len(),
                    path.display()
                );
            }
            Ok(())
        }
        Command::Package { interface, from, out, force } => {
            let warn = |w: &str| eprintln!("warning: {}: {w} (docs/learners.md#options)", interface.display());
            for path in learning_controller::packager::write_fmus(&interface, &from, &out, force, warn)? {
                outln!("wrote {}", path.display());
            }
            Ok(())
        }
        Command::Interface { interface } => {
            // Checked as the packager checks it, model descriptions and all, so that what reads a
            // file through this command refuses exactly what the packager refuses.
            let text = learning_controller::read_interface(&interface)?;
            let package = learning_controller::package(&text).map_err(|e| format!("{}: {e}", interface.display()))?;
            outln!("{}", serde_json::to_string_pretty(&package.interface).expect("an interface writes as JSON"));
            Ok(())
        }
        Command::Bench { steps, runs, workload_runs, workload_only, out } => {
            let r = bench::run(steps, runs, workload_runs.max(1), workload_only);
            bench::print(&r);
            std::fs::create_dir_all(&out).map_err(|e| e.to_string())?;
            let path = out.join("bench.json");
            std::fs::write(&path, serde_json::to_string_pretty(&r).expect("serializes")).map_err(|e| e.to_string())?;
            outln!("wrote {}", path.display());
            Ok(())
        }
    }
}

fn main() {
    if let Err(e) = main_result() {
        eprintln!("adhdp-run: {e}");
        std::process::exit(2);
    }
}
