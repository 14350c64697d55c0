//! The experiment's configuration from defaults, an optional TOML file and `--set key=value`.
//!
//! A key is the option's name, the same as the FMU parameter's (`lambda`, `lc0`, `lr_decrement`,
//! `theta2`, `scale_dq1`, `stuck_reinit`), or a dotted path into the configuration
//! (`learner.schedule.lc0`) where a name is ambiguous (`plant.seed`, `learner.seed`); a name of
//! both plants means the one of the configured `system`. A value is JSON (`0.5`, `true`, `1`) or,
//! failing that, a string (`stop_rule=absolute`); a choice takes its name or its FMU code.

use experiment::ExperimentConfig;
use serde_json::Value;

pub fn load(file: Option<&std::path::Path>, sets: &[String]) -> Result<ExperimentConfig, String> {
    let base = match file {
        None => ExperimentConfig::default(),
        Some(path) => {
            let text = std::fs::read_to_string(path).map_err(|e| format!("cannot read {}: {e}", path.display()))?;
            toml::from_str(&text).map_err(|e| format!("{}: {e}", path.display()))?
        }
    };
    let mut tree = serde_json::to_value(&base).expect("the config serializes");
    for set in sets {
        apply(&mut tree, set)?;
    }
    let cfg: ExperimentConfig = serde_json::from_value(tree).map_err(|e| format!("invalid configuration: {e}"))?;
    cfg.validate()?;
    Ok(cfg)
}

/// The dotted paths of every leaf of the tree.
fn leaves(v: &Value, prefix: &str, out: &mut Vec<String>) {
    match v {
        Value::Object(map) => {
            for (k, child) in map {
                leaves(child, &if prefix.is_empty() { k.clone() } else { format!("{prefix}.{k}") }, out);
            }
        }
        _ => out.push(prefix.to_owned()),
    }
}

fn resolve(tree: &Value, key: &str) -> Result<String, String> {
    let mut all = Vec::new();
    leaves(tree, "", &mut all);
    if all.iter().any(|p| p == key || p.starts_with(&format!("{key}."))) {
        return Ok(key.to_owned());
    }
    // A leaf name, or the tail of a path: `lambda`, `stuck.stuck_reinit`.
    let suffix = format!(".{key}");
    let other_plant =
        if tree.get("system").and_then(Value::as_str) == Some("cartpole") { "plant." } else { "cartpole." };
    let matches: Vec<&String> =
        all.iter().filter(|p| (p.ends_with(&suffix) || *p == key) && !p.starts_with(other_plant)).collect();
    match matches.as_slice() {
        [one] => Ok((*one).clone()),
        [] => Err(format!("unknown option '{key}'; options are: {}", all.join(", "))),
        many => Err(format!(
            "option '{key}' is ambiguous: {}",
            many.iter().map(|s| s.as_str()).collect::<Vec<_>>().join(", ")
        )),
    }
}

/// The one value parser of `--set` and `--grid` values: `true`/`false` in any case, then JSON (a
/// number, a list), else the text as a string (a choice's name). The Python harness parses the
/// same way (`pendubot_adhdp.params.parse_value`).
pub fn parse_value(raw: &str) -> Value {
    let raw = raw.trim();
    if raw.eq_ignore_ascii_case("true") || raw.eq_ignore_ascii_case("false") {
        return Value::Bool(raw.eq_ignore_ascii_case("true"));
    }
    serde_json::from_str(raw).unwrap_or_else(|_| Value::String(raw.to_owned()))
}

/// Every combination of the `key=v1,v2,...` lists, the last list fastest, as (key, raw value) pairs.
pub fn grid(axes: &[String]) -> Result<Vec<Vec<(String, String)>>, String> {
    let mut combos: Vec<Vec<(String, String)>> = vec![vec![]];
    for axis in axes {
        let (k, vs) = axis.split_once('=').ok_or_else(|| format!("'{axis}' is not key=v1,v2,..."))?;
        let k = k.trim();
        combos = combos
            .into_iter()
            .flat_map(|c| vs.split(',').map(move |v| [c.clone(), vec![(k.to_owned(), v.trim().to_owned())]].concat()))
            .collect();
    }
    Ok(combos)
}

pub fn apply(tree: &mut Value, set: &str) -> Result<(), String> {
    let (key, raw) = set.split_once('=').ok_or_else(|| format!("'{set}' is not key=value"))?;
    let path = resolve(tree, key.trim())?;
    let value = parse_value(raw);
    let mut node = &mut *tree;
    for part in path.split('.') {
        node = match node {
            Value::Object(map) => map.get_mut(part).ok_or_else(|| format!("unknown option '{path}'"))?,
            Value::Array(items) => {
                let i: usize = part.parse().map_err(|_| format!("'{part}' in '{path}' is not an index"))?;
                let len = items.len();
                items.get_mut(i).ok_or_else(|| format!("index {i} of '{path}' is out of range (length {len})"))?
            }
            _ => return Err(format!("'{path}' goes below a value")),
        };
    }
    *node = value;
    Ok(())
}

/// `key=value` for every leaf that differs from the defaults, for printing next to results.
pub fn differences(cfg: &ExperimentConfig) -> Vec<String> {
    let (now, default) =
        (serde_json::to_value(cfg).unwrap(), serde_json::to_value(ExperimentConfig::default()).unwrap());
    let mut paths = Vec::new();
    leaves(&now, "", &mut paths);
    paths
        .into_iter()
        .filter_map(|p| {
            let get = |v: &Value| p.split('.').try_fold(v, |v, k| v.get(k)).cloned();
            let (a, b) = (get(&now), get(&default));
            (a != b).then(|| format!("{p}={}", a.map(|v| v.to_string()).unwrap_or_default()))
        })
        .collect()
}

/// Every leaf as `key=value`.
pub fn all(cfg: &ExperimentConfig) -> Vec<String> {
    let now = serde_json::to_value(cfg).unwrap();
    let mut paths = Vec::new();
    leaves(&now, "", &mut paths);
    paths.into_iter().map(|p| format!("{p}={}", p.split('.').try_fold(&now, |v, k| v.get(k)).unwrap())).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn presets_load_and_validate() {
        let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../presets");
        let literal = load(Some(&dir.join("literal.toml")), &[]).unwrap();
        assert_eq!(literal.learner.stop_rule, learners::StopRule::Absolute);
        assert!(!literal.learner.stuck.enabled);
        let cartpole = load(Some(&dir.join("cartpole-si.toml")), &[]).unwrap();
        assert_eq!(cartpole.system, experiment::System::Cartpole);
        assert_eq!((cartpole.learner.tau_max, cartpole.protocol.max_trials), (10.0, 1000));
    }

    #[test]
    fn keys_are_the_fmu_names_or_paths() {
        let sets = ["lambda=0.5", "theta2=0.0106", "learner.schedule.lc0=0.1", "stop_rule=absolute", "max_trials=10"];
        let more = ["stuck_reinit=false", "scale_dq1=3", "lr_decrement=0.04", "trace_kind=2", "g=9.8"];
        let cfg = load(None, &sets.iter().chain(&more).map(|s| s.to_string()).collect::<Vec<_>>()).unwrap();
        assert_eq!(cfg.learner.schedule.decrement, 0.04);
        assert_eq!(cfg.learner.trace_kind, learners::TraceKind::Dutch);
        assert_eq!(cfg.plant.params.g, 9.8);
        assert_eq!(cfg.learner.input_scale[1], 3.0);
        assert!(!cfg.learner.stuck.enabled);
        assert_eq!(cfg.learner.lambda, 0.5);
        assert_eq!(cfg.plant.params.theta[1], 0.0106);
        assert_eq!(cfg.learner.schedule.lc0, 0.1);
        assert_eq!(cfg.learner.stop_rule, learners::StopRule::Absolute);
        assert_eq!(cfg.protocol.max_trials, 10);
        let diff = differences(&cfg);
        assert!(diff.contains(&"learner.lambda=0.5".to_string()), "{diff:?}");
        assert!(load(None, &["seed=3".into()]).unwrap_err().contains("ambiguous"));
        assert!(load(None, &["nonsense=3".into()]).unwrap_err().contains("unknown option"));
        assert!(load(None, &["lambda=2".into()]).unwrap_err().contains("lambda"));
    }
}
