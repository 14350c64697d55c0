//! The option table against what it describes: every option is one field of the configuration's
//! serialized form and binds that field alone; validation accepts each range's bounds and refuses
//! what lies beyond; each learner runs at every bound; docs/learners.md shows the table as it is.

use learners::options::{Group, markdown, table_markers};
use learners::{Access, AnyLearner, Bound, LearnerConfig, OPTIONS};
use serde_json::Value;

/// The leaves of the configuration's JSON form by their last key (every option's name is one).
fn leaves(cfg: &LearnerConfig) -> Vec<(String, Value)> {
    fn walk(v: &Value, key: &str, out: &mut Vec<(String, Value)>) {
        match v {
            Value::Object(map) => map.iter().for_each(|(k, child)| walk(child, k, out)),
            _ => out.push((key.to_owned(), v.clone())),
        }
    }
    let mut out = Vec::new();
    walk(&serde_json::to_value(cfg).unwrap(), "", &mut out);
    out
}

/// The fields of the configuration that are no option: a plant's shape comes from its interface
/// file (docs/own-plant.md), a list of states and actuators, not one value.
const NOT_OPTIONS: [&str; 1] = ["plant"];

#[test]
fn every_serialized_field_is_one_option_and_every_option_one_field() {
    let mut names: Vec<&str> = OPTIONS.iter().map(|o| o.name).collect();
    let mut keys: Vec<String> = leaves(&LearnerConfig::default())
        .into_iter()
        .map(|(k, _)| k)
        .filter(|k| !NOT_OPTIONS.contains(&k.as_str()))
        .collect();
    names.sort_unstable();
    keys.sort_unstable();
    assert_eq!(names, keys);
}

/// A value in range other than the default.
fn other(o: &learners::LearnerOption, cfg: &mut LearnerConfig) {
    match o.access {
        Access::Real(get, set) => {
            let d = get(cfg);
            let v = match o.max {
                Bound::Inclusive(hi) | Bound::Exclusive(hi) if d + 0.25 >= hi => d - 0.25,
                _ => d + 0.25,
            };
            set(cfg, v)
        }
        Access::Integer(get, set) => {
            let d = get(cfg);
            set(cfg, if o.int_max.is_some_and(|hi| d >= hi) { d - 1 } else { d + 1 })
        }
        Access::Flag(get, set) => set(cfg, !get(cfg)),
        Access::Choice(get, set, items) => set(cfg, (get(cfg) + 1) % items().len() as i32),
    }
}

#[test]
fn each_option_sets_the_field_of_its_name_and_no_other() {
    let default = leaves(&LearnerConfig::default());
    for o in OPTIONS.iter() {
        let mut cfg = LearnerConfig::default();
        other(o, &mut cfg);
        let changed: Vec<String> =
            leaves(&cfg).into_iter().zip(&default).filter(|((_, a), (_, b))| a != b).map(|((k, _), _)| k).collect();
        assert_eq!(changed, [o.name], "{}", o.name);
        cfg.validate().unwrap_or_else(|e| panic!("{}: {e}", o.name));
    }
}

/// The ends of each range: what validation must accept and what it must refuse next to them.
fn ends(o: &learners::LearnerOption) -> Vec<(f64, bool)> {
    let mut out = vec![];
    for (b, up) in [(o.min, false), (o.max, true)] {
        let beyond = |v: f64| if up { v.next_up() } else { v.next_down() };
        let inside = |v: f64| if up { v.next_down() } else { v.next_up() };
        match b {
            Bound::Inclusive(v) => out.extend([(v, true), (beyond(v), false)]),
            Bound::Exclusive(v) => out.extend([(inside(v), true), (v, false)]),
            Bound::Unbounded => out.push((if up { f64::INFINITY } else { f64::NEG_INFINITY }, false)),
        }
    }
    out.push((f64::NAN, false));
    out
}

#[test]
fn validation_accepts_each_bound_and_refuses_just_beyond_it_by_name() {
    for o in OPTIONS.iter() {
        let mut cases: Vec<(LearnerConfig, String, bool)> = vec![];
        match o.access {
            Access::Real(_, set) => {
                for (v, ok) in ends(o) {
                    let mut cfg = LearnerConfig::default();
                    set(&mut cfg, v);
                    cases.push((cfg, format!("{v}"), ok));
                }
            }
            Access::Integer(_, set) => {
                let mut at = vec![(o.int_min, true), (o.int_min - 1, false)];
                if let Some(hi) = o.int_max {
                    at.extend([(hi, true), (hi + 1, false)]);
                }
                for (v, ok) in at {
                    if v < 0 {
                        continue; // the field is unsigned: -1 does not exist
                    }
                    let mut cfg = LearnerConfig::default();
                    set(&mut cfg, v);
                    cases.push((cfg, v.to_string(), ok));
                }
            }
            Access::Flag(..) | Access::Choice(..) => continue,
        }
        for (cfg, v, ok) in cases {
            match cfg.validate() {
                Ok(()) => assert!(ok, "{} = {v} accepted outside {}", o.name, o.range_text()),
                Err(e) => {
                    assert!(!ok, "{} = {v} refused inside {}: {e}", o.name, o.range_text());
                    assert!(e.starts_with(&format!("{} = ", o.name)) && e.contains(&o.range_text()), "{e}");
                }
            }
        }
    }
}

/// Every learner, 400 steps at each accepted end of every range (the others at their defaults):
/// it builds, its outputs are finite, and no step trains more cycles than the maxima allow.
#[test]
fn every_learner_runs_at_every_bound() {
    let mut configs = vec![];
    for o in OPTIONS.iter() {
        match o.access {
            Access::Real(_, set) => {
                for (v, ok) in ends(o) {
                    if ok {
                        let mut cfg = LearnerConfig::default();
                        set(&mut cfg, v);
                        configs.push((format!("{} = {v}", o.name), cfg));
                    }
                }
            }
            Access::Integer(_, set) => {
                for v in [Some(o.int_min), o.int_max].into_iter().flatten() {
                    let mut cfg = LearnerConfig::default();
                    set(&mut cfg, v);
                    configs.push((format!("{} = {v}", o.name), cfg));
                }
            }
            Access::Flag(get, set) => {
                let mut cfg = LearnerConfig::default();
                let flipped = !get(&cfg);
                set(&mut cfg, flipped);
                configs.push((format!("{} flipped", o.name), cfg));
            }
            Access::Choice(_, set, items) => {
                for code in 0..items().len() as i32 {
                    let mut cfg = LearnerConfig::default();
                    set(&mut cfg, code);
                    configs.push((format!("{} = {code}", o.name), cfg));
                }
            }
        }
    }
    for (what, base) in configs {
        for algorithm in [learners::Algorithm::Adhdp, learners::Algorithm::Hdp, learners::Algorithm::ModelLqr] {
            let cfg = LearnerConfig { algorithm, ..base.clone() };
            let mut l = AnyLearner::new(cfg.clone()).unwrap_or_else(|e| panic!("{what}, {algorithm:?}: {e}"));
            let mut x = [0.05, -0.1, 0.02, 0.3];
            for k in 0..400 {
                let r = if k % 97 == 96 { -1.0 } else { 0.0 };
                let rep = l.step(&x, r);
                assert!(rep.u.is_finite() && rep.tau.is_finite(), "{what}, {algorithm:?}, step {k}: {rep:?}");
                assert!(rep.critic_cycles <= cfg.nc.max(1) && rep.actor_cycles <= cfg.na.max(1), "{what}");
                x = [x[1] * 0.01 + x[0], -x[0] + 0.5 * rep.tau, x[3] * 0.01 + x[2], -x[2] - 0.5 * rep.tau];
            }
        }
    }
}

#[test]
fn the_learners_page_shows_the_option_table() {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../docs/learners.md");
    let markers: Vec<(String, String)> = Group::ALL.iter().map(|&g| table_markers(g)).collect();
    let blocks: Vec<(&str, &str, String)> =
        markers.iter().zip(Group::ALL).map(|((b, e), g)| (b.as_str(), e.as_str(), markdown(g))).collect();
    if let Err(e) = simkit::generated::check_blocks(&path, "option table", &blocks) {
        panic!("{e}");
    }
}

/// What an FMU declares of a range: its inclusive bounds, and nothing for an exclusive one.
#[test]
fn an_fmu_declares_the_inclusive_bounds_only() {
    assert_eq!(Bound::Inclusive(0.25).declared(), Some(0.25));
    assert_eq!(Bound::Exclusive(0.0).declared(), None);
    assert_eq!(Bound::Unbounded.declared(), None);
    let lambda = learners::options::option("lambda").unwrap();
    assert_eq!((lambda.min.declared(), lambda.max.declared()), (Some(0.0), Some(1.0)));
    let tau_max = learners::options::option("tau_max").unwrap();
    assert_eq!((tau_max.min.declared(), tau_max.max.declared()), (None, None));
}

/// The steps of a learner on a toy linear plant, with a failure every 97 steps.
fn reports(cfg: LearnerConfig) -> Vec<String> {
    let mut l = AnyLearner::new(cfg).unwrap();
    let mut x = [0.05, -0.1, 0.02, 0.3];
    (0..400)
        .map(|k| {
            let rep = l.step(&x, if k % 97 == 96 { -1.0 } else { 0.0 });
            x = [x[1] * 0.01 + x[0], -x[0] + 0.5 * rep.tau, x[3] * 0.01 + x[2], -x[2] - 0.5 * rep.tau];
            format!("{rep:?}")
        })
        .collect()
}

/// Options a learner reads whose effect these two short toy runs never reach: the critic's first
/// rate and stop threshold at these errors, the renormalization threshold, the stuck rule (off
/// by default), settling (after long trials) and the compare rule's margin (its rule is off).
const READ_WITHOUT_EFFECT_HERE: [&str; 7] =
    ["lc0", "Tc", "critic_renorm", "stuck_trials", "stuck_tolerance", "settle_steps", "compare_margin"];

/// What a packaged controller leaves out is what its learner never reads: another value of any
/// option a learner does not use leaves every step of that learner as it was, from the defaults
/// and from a configuration whose optional parts (exploration, the forward view) are on. And what
/// it declares is read: another value of each changes some step, but for the few whose effect
/// these runs do not reach.
#[test]
fn an_option_a_learner_does_not_use_changes_none_of_its_steps() {
    let mut gates_on = LearnerConfig::default();
    for o in ["explore_sigma", "forward_view"].map(|n| learners::options::option(n).unwrap()) {
        other(o, &mut gates_on);
    }
    for algorithm in [learners::Algorithm::Adhdp, learners::Algorithm::Hdp, learners::Algorithm::ModelLqr] {
        let mut effect = vec![false; OPTIONS.len()];
        for start in [LearnerConfig::default(), gates_on.clone()] {
            let base = LearnerConfig { algorithm, ..start };
            let expected = reports(base.clone());
            for (i, o) in OPTIONS.iter().enumerate() {
                let mut cfg = base.clone();
                other(o, &mut cfg);
                let changed = reports(cfg) != expected;
                assert!(
                    o.used_by(algorithm) || !changed,
                    "{algorithm:?} reads {}, which used_by says it does not",
                    o.name
                );
                effect[i] |= changed;
            }
        }
        let used: Vec<&str> = OPTIONS.iter().filter(|o| o.used_by(algorithm)).map(|o| o.name).collect();
        let idle: Vec<&str> =
            OPTIONS.iter().zip(&effect).filter(|(o, e)| o.used_by(algorithm) && !**e).map(|(o, _)| o.name).collect();
        println!("{algorithm:?}: {} of {} options used; without effect here: {idle:?}", used.len(), OPTIONS.len());
        assert!(idle.iter().all(|n| READ_WITHOUT_EFFECT_HERE.contains(n)), "{algorithm:?} declares unread {idle:?}");
        if algorithm == learners::Algorithm::ModelLqr {
            assert!(used.len() < 20, "model_lqr reads {used:?}");
        }
    }
}
