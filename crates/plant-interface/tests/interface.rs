//! The shipped interface files describe the shipped FMUs and give the learners' configurations
//! the project uses for them; a wrong field is refused with a message that names it.

use std::path::Path;

use learners::{Algorithm, LearnerConfig};
use plant_interface::{ActuatorKind, Failure, PlantInterface};

fn root() -> &'static Path {
    Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/../.."))
}

fn example(name: &str) -> PlantInterface {
    PlantInterface::read(&root().join("interfaces").join(format!("{name}.toml"))).unwrap()
}

/// The `<ScalarVariable ...>` opening tag of `name` in a checked-in model description.
fn variable<'a>(xml: &'a str, name: &str) -> &'a str {
    let start = xml.find(&format!("<ScalarVariable name=\"{name}\" ")).unwrap_or_else(|| panic!("no {name}"));
    &xml[start..start + xml[start..].find('>').unwrap()]
}

#[test]
fn each_example_names_its_fmus_variables_and_step() {
    for (file, model) in [("pendubot", "Pendubot"), ("cartpole", "CartPole")] {
        let interface = example(file);
        let xml = std::fs::read_to_string(root().join(format!("modelDescription/{model}.xml"))).unwrap();
        assert_eq!(interface.plant.name, model);
        for s in &interface.states {
            let v = variable(&xml, &s.name);
            assert!(v.contains("causality=\"output\""), "{file}: {} is an output of {model}.fmu", s.name);
            let unit = s.unit.as_deref().unwrap();
            assert!(
                xml.contains(&format!("name=\"{}\"", s.name))
                    && xml[xml.find(v).unwrap()..].contains(&format!("unit=\"{unit}\""))
            );
        }
        for a in &interface.actuators {
            assert!(variable(&xml, &a.name).contains("causality=\"input\""), "{file}: {} is an input", a.name);
        }
        let input = interface.failure.input().unwrap();
        assert!(variable(&xml, input).contains("causality=\"output\""), "{file}: {input} is an output of the plant");
        assert!(xml.contains(&format!("stepSize=\"{}\"", interface.plant.sample_period)), "{file}: the FMU's step");
    }
}

/// The default model_lqr configuration with the plant shape its pendubot defaults amount to.
fn default_model_lqr_as_a_shape() -> LearnerConfig {
    let d = LearnerConfig { algorithm: Algorithm::ModelLqr, ..LearnerConfig::default() };
    let states = (0..4).map(|i| learners::StateSpec { scale: d.input_scale[i], weight: d.model_lqr.q[i] }).collect();
    let actuators = vec![learners::ActuatorSpec { min: -d.tau_max, max: d.tau_max, actuation: d.actuation }];
    LearnerConfig { plant: Some(learners::PlantShape { states, actuators }), ..d }
}

#[test]
fn the_pendubot_example_is_the_default_model_lqr_controller() {
    let cfg = example("pendubot").learner_config().unwrap();
    assert_eq!(cfg, default_model_lqr_as_a_shape());
    // And it acts as the default learner, step for step, bit for bit: through trials that fail,
    // exploration, fits and designs.
    let mut shaped = learners::AnyLearner::new(cfg).unwrap();
    let mut default =
        learners::AnyLearner::new(LearnerConfig { algorithm: Algorithm::ModelLqr, ..LearnerConfig::default() })
            .unwrap();
    let mut x = [0.01, 0.0, -0.02, 0.0];
    for t in 0..3000 {
        let r = if t % 400 == 399 { -1.0 } else { 0.0 };
        let (a, b) = (shaped.step(&x, r), default.step(&x, r));
        assert_eq!(a, b, "step {t}");
        assert_eq!(shaped.gain(), default.gain(), "step {t}");
        // A linear plant of the pendubot's shape, unstable, driven by the torque.
        x = [
            x[0] + 0.01 * x[1],
            x[1] + 0.3 * x[0] - 0.2 * x[2] + 0.5 * a.tau,
            x[2] + 0.01 * x[3],
            x[3] - 0.4 * x[0] + 0.6 * x[2] - 0.7 * a.tau,
        ];
        if r < 0.0 {
            x = [0.01 * (t as f64).sin(), 0.0, -0.01, 0.0];
        }
    }
    assert!(default.counters().designs > 10, "{:?}", default.counters());
}

#[test]
fn the_cartpole_example_takes_the_scales_and_force_of_si_and_wangs_preset() {
    let interface = example("cartpole");
    let preset: toml::Table =
        toml::from_str(&std::fs::read_to_string(root().join("presets/cartpole-si.toml")).unwrap()).unwrap();
    let learner = preset["learner"].as_table().unwrap();
    let scales = learner["input_scale"].as_table().unwrap();
    let cfg = interface.learner_config().unwrap();
    let tau_max = learner["tau_max"].as_float().unwrap();
    let mut expected = LearnerConfig { tau_max, ..default_model_lqr_as_a_shape() };
    let plant = expected.plant.as_mut().unwrap();
    for (i, name) in ["scale_q1", "scale_dq1", "scale_q2", "scale_dq2"].into_iter().enumerate() {
        plant.states[i].scale = scales[name].as_float().unwrap();
    }
    (plant.actuators[0].min, plant.actuators[0].max) = (-tau_max, tau_max);
    assert_eq!(cfg, expected);
    assert_eq!(interface.actuators[0].kind, ActuatorKind::BangBang);
    assert_eq!(interface.failure, Failure::Reward { input: "r".into() });
}

#[test]
fn options_are_set_by_name_with_their_types_and_ranges() {
    let base = std::fs::read_to_string(root().join("interfaces/pendubot.toml")).unwrap();
    let with = |options: &str| {
        let text = base.replace("[learner.options]\nseed = 0", &format!("[learner.options]\n{options}"));
        PlantInterface::from_toml(&text).and_then(|i| i.learner_config())
    };
    let cfg =
        with("lqr_r = 2\nlqr_every = 7\nlearning = false\nlqr_explore = \"random_surface\"\nstop_rule = 1").unwrap();
    assert_eq!(
        (cfg.model_lqr.r, cfg.model_lqr.every, cfg.learning, cfg.stop_rule),
        (2.0, 7, false, learners::StopRule::Absolute)
    );
    assert_eq!(format!("{:?}", cfg.model_lqr.explore), "RandomSurface");
    for (options, message) in [
        ("lqr_r = 0.0", "learner.options: lqr_r = 0 must be finite and > 0"),
        ("Nc = 10001", "learner.options.Nc: Nc = 10001 must be 0 … 10000"),
        ("Nc = -1", "learner.options.Nc: Nc = -1 must be"),
        ("learning = 1", "learner.options.learning: 1 is not true or false"),
        ("lqr_every = 1.5", "learner.options.lqr_every: 1.5 is not an integer"),
        ("stop_rule = \"sometimes\"", "learner.options.stop_rule: \"sometimes\" is none of 0 = half_square"),
        ("stop_rule = 7", "learner.options.stop_rule: 7 is none of"),
        ("gravity = 9.81", "learner.options.gravity: no such option"),
        ("tau_max = 1.0", "learner.options.tau_max: set by the actuator's min and max"),
        ("scale_dq2 = 1.0", "learner.options.scale_dq2: set by the scale of the fourth state"),
        ("algorithm = \"adhdp\"", "learner.options.algorithm: set by learner.algorithm"),
    ] {
        let error = with(options).unwrap_err();
        assert!(error.contains(message), "{options}: {error}");
    }
}

#[test]
fn options_the_learner_does_not_read_are_named_and_the_shipped_files_set_none() {
    for file in ["pendubot", "cartpole"] {
        assert_eq!(example(file).unread_options(), Vec::<&str>::new(), "{file}");
    }
    let base = std::fs::read_to_string(root().join("interfaces/pendubot.toml")).unwrap();
    let unread = |algorithm: &str, options: &str| {
        let text = base
            .replace("algorithm = \"model_lqr\"", &format!("algorithm = \"{algorithm}\""))
            .replace("[learner.options]\nseed = 0", &format!("[learner.options]\nseed = 0\n{options}"));
        let interface = PlantInterface::from_toml(&text).unwrap();
        interface.unread_options().into_iter().map(str::to_owned).collect::<Vec<_>>()
    };
    // model_lqr reads no discount, trace, network or schedule; its own lqr_ options it does.
    let network = "gamma = 0.95\nlambda = 0.5\nNc = 3\nlc0 = 0.1";
    assert_eq!(
        unread("model_lqr", &format!("{network}\nlqr_r = 2\nlearning = false")),
        ["Nc", "gamma", "lambda", "lc0"]
    );
    // The network learners read those and not model_lqr's; hdp has no action-dependent critic.
    assert_eq!(unread("adhdp", &format!("{network}\nlqr_r = 2\ncritic_action = 1")), ["lqr_r"]);
    assert_eq!(unread("hdp", "gamma = 0.95\ncritic_action = 1"), ["critic_action"]);
    // What is no option, or is set by the interface's own fields, is refused elsewhere, not named here.
    assert_eq!(unread("model_lqr", "gravity = 9.81\ntau_max = 1.0"), Vec::<String>::new());
}

#[test]
fn a_wrong_field_is_refused_by_name() {
    let base = std::fs::read_to_string(root().join("interfaces/pendubot.toml")).unwrap();
    for (from, to, message) in [
        ("sample_period = 0.01", "sample_period = 0.0", "plant.sample_period = 0 must be finite and > 0"),
        ("scale = 0.6981317007977318 # 40 deg", "scale = -1.0", "states[0] (q1).scale = -1 must be finite and > 0"),
        (
            "failure_bound = 0.20943951023931956",
            "failure_bound = 0.0",
            "states[2] (q2).failure_bound = 0 must be finite and > 0",
        ),
        ("min = -0.5", "min = 0.5", "actuators[0] (tau): min = 0.5 and max = 0.5 must be finite with min < max"),
        ("name = \"dq2\"", "name = \"q1\"", "states[3]: name 'q1' is already the name of states[0]"),
        ("name = \"tau\"", "name = \"2tau\"", "actuators[0]: name '2tau' must start with a letter"),
        ("input = \"r\"", "input = \"q2\"", "failure.input: name 'q2' is already the name of states[2]"),
        ("kind = \"bang_bang\"", "kind = \"pwm\"", "unknown variant `pwm`"),
        (
            "algorithm = \"model_lqr\"",
            "algorithm = \"pid\"",
            "learner.algorithm = 'pid' is none of adhdp, hdp, model_lqr",
        ),
        ("source = \"reward\"\ninput = \"r\"", "source = \"sensor\"", "unknown variant `sensor`"),
        ("[plant]", "[plant]\ncolour = \"red\"", "unknown field `colour`"),
    ] {
        assert!(base.contains(from), "{from}");
        let error = PlantInterface::from_toml(&base.replacen(from, to, 1)).unwrap_err();
        assert!(error.contains(message), "{to}: {error}");
    }
    let unbounded =
        base.replace("failure_bound = 0.6981317007977318", "").replace("failure_bound = 0.20943951023931956", "");
    let error = PlantInterface::from_toml(&unbounded.replace("source = \"reward\"\ninput = \"r\"", "source = \"box\""))
        .unwrap_err();
    assert!(error.contains("failure.source = \"box\" needs a failure_bound"), "{error}");
}

#[test]
fn shapes_and_actuators_the_learners_cannot_take_are_refused_at_configuration() {
    let base = std::fs::read_to_string(root().join("interfaces/pendubot.toml")).unwrap();
    let with = |from: &str, to: &str| PlantInterface::from_toml(&base.replacen(from, to, 1)).unwrap().learner_config();
    // model_lqr takes a fifth state and asymmetric limits; the network learners do not.
    let extra_state = "[[states]]\nname = \"x5\"\nscale = 1.0\n\n[[actuators]]";
    let cfg = with("[[actuators]]", extra_state).unwrap();
    assert_eq!((cfg.states(), cfg.actuators()), (5, 1));
    let adhdp = |text: String| text.replace("algorithm = \"model_lqr\"", "algorithm = \"adhdp\"");
    let error = PlantInterface::from_toml(&adhdp(base.replacen("[[actuators]]", extra_state, 1)))
        .unwrap()
        .learner_config()
        .unwrap_err();
    assert!(error.contains("5 states and 1 actuators: adhdp takes 4 states and 1 actuator"), "{error}");
    assert_eq!(with("min = -0.5", "min = -0.25").unwrap().actuator(0).min, -0.25);
    let error =
        PlantInterface::from_toml(&adhdp(base.replacen("min = -0.5", "min = -0.25", 1))).unwrap().learner_config();
    assert!(error.unwrap_err().contains("adhdp acts within +-tau_max, so min must be -max"));
    for (from, to, message) in [
        ("min = -0.5", "min = 0.1", "model_lqr regulates about zero action, so min <= 0 < max"),
        ("seed = 0", "lqr_dq1 = 3.5\nlqr_q7 = 1.0", "learner.options.lqr_q7: no such option"),
        ("name = \"dq2\"", "name = \"every\"", "names this state's cost weight lqr_every, which is another option"),
        ("seed = 0", "lqr_dq1 = \"heavy\"", "learner.options.lqr_dq1: \"heavy\" is not a number"),
    ] {
        let error = with(from, to).unwrap_err();
        assert!(error.contains(message), "{to}: {error}");
    }
    // A state's weight by its name.
    let cfg = with("seed = 0", "lqr_dq1 = 3.5").unwrap();
    assert_eq!((0..4).map(|i| cfg.lqr_weight(i)).collect::<Vec<_>>(), [1.0, 3.5, 1.0, 1.0]);
    let cartpole = std::fs::read_to_string(root().join("interfaces/cartpole.toml")).unwrap();
    let weighted = cartpole.replacen(
        "algorithm = \"model_lqr\"",
        "algorithm = \"model_lqr\"\n\n[learner.options]\nlqr_q1 = 2.0",
        1,
    );
    let error = PlantInterface::from_toml(&weighted).unwrap().learner_config().unwrap_err();
    assert!(error.contains("named by this interface's states: lqr_theta, lqr_dtheta, lqr_x, lqr_dx"), "{error}");
}

#[test]
fn a_continuous_actuator_sets_the_learners_continuous_actuation() {
    let base = std::fs::read_to_string(root().join("interfaces/pendubot.toml")).unwrap();
    let cfg = PlantInterface::from_toml(&base.replacen("kind = \"bang_bang\"", "kind = \"continuous\"", 1))
        .unwrap()
        .learner_config()
        .unwrap();
    assert_eq!((cfg.actuation, cfg.tau_max), (learners::Actuation::Continuous, 0.5));
    let error = PlantInterface::from_toml(&base.replace("seed = 0", "actuation = \"continuous\""))
        .unwrap()
        .learner_config()
        .unwrap_err();
    assert!(error.contains("learner.options.actuation: set by the actuator's kind"), "{error}");
}

#[test]
fn failure_inputs_default_to_r_and_failed_and_names_may_start_with_an_underscore() {
    let base = std::fs::read_to_string(root().join("interfaces/pendubot.toml")).unwrap();
    let without_input = base.replace("input = \"r\"\n", "");
    assert_eq!(PlantInterface::from_toml(&without_input).unwrap().failure.input(), Some("r"));
    let flag = without_input.replace("source = \"reward\"", "source = \"failure\"");
    assert_eq!(PlantInterface::from_toml(&flag).unwrap().failure.input(), Some("failed"));
    for name in ["_q1", "q_1"] {
        let renamed = base.replace("name = \"q1\"", &format!("name = \"{name}\""));
        assert_eq!(PlantInterface::from_toml(&renamed).unwrap().states[0].name, name);
    }
    let dashed = base.replace("name = \"q1\"", "name = \"q-1\"");
    assert!(PlantInterface::from_toml(&dashed).unwrap_err().contains("name 'q-1' must start with a letter"));
}

#[test]
fn extremes_that_cannot_work_and_keys_no_table_takes_are_refused_with_the_reason() {
    let base = std::fs::read_to_string(root().join("interfaces/pendubot.toml")).unwrap();
    let box_failure = base.replace("source = \"reward\"\ninput = \"r\"", "source = \"box\"");
    let long = "x".repeat(65);
    for (text, message) in [
        (
            box_failure.replace("[failure]\nsource = \"box\"", "[failure]\nsource = \"box\"\ninput = \"r\""),
            "unknown field `input`",
        ),
        (
            box_failure.replace("[failure]\nsource = \"box\"", "[failure]\nsource = \"box\"\nbound = 1.0"),
            "unknown field `bound`",
        ),
        (base.replacen("scale = 0.6981317007977318 # 40 deg", "scale = 5e-324", 1), "(q1).scale = 5e-324 is outside"),
        (
            base.replacen("scale = 0.6981317007977318 # 40 deg", "scale = 2e6", 1),
            "(q1).scale = 2000000 is outside 1e-6 … 1e6",
        ),
        (
            base.replacen("min = -0.5\nmax = 0.5", "min = -1e308\nmax = 1e308", 1),
            "min = -1e308 and max = 1e308: the larger magnitude must be within 1e-6 … 1e6",
        ),
        (base.replacen("min = -0.5\nmax = 0.5", "min = -1e-7\nmax = 1e-7", 1), "must be within 1e-6 … 1e6"),
        (
            base.replacen("sample_period = 0.01", "sample_period = 1e-12", 1),
            "plant.sample_period = 1e-12 is outside 1e-6 … 8.64e4",
        ),
        (base.replacen("sample_period = 0.01", "sample_period = 1e9", 1), "is outside 1e-6 … 8.64e4"),
        (
            base.replacen("name = \"Pendubot\"", &format!("name = \"{}\"", "P".repeat(300)), 1),
            "plant.name has 300 characters; at most 64",
        ),
        (
            base.replacen("name = \"q1\"", &format!("name = \"{long}\""), 1),
            "states[0]: name 'xxxxxxxxxxxxxxxx…' has 65 characters",
        ),
        (base.replacen("unit = \"rad\"", "unit = \"\"", 1), "states[0] (q1).unit is empty"),
        (
            base.replacen("description = \"Torque on joint 1\"", &format!("description = \"{}\"", "d".repeat(1001)), 1),
            "actuators[0] (tau).description has 1001 characters; at most 1000",
        ),
        (
            base.replacen("[plant]", &format!("# {}\n[plant]", "c".repeat(1 << 20)), 1),
            "an interface file has at most 1048576",
        ),
    ] {
        let error = PlantInterface::from_toml(&text).unwrap_err();
        assert!(error.contains(message), "{message}: {error}");
    }
    // The ends of the ranges are taken.
    for (from, to) in [
        ("scale = 0.6981317007977318 # 40 deg", "scale = 1e-6"),
        ("scale = 0.6981317007977318 # 40 deg", "scale = 1e6"),
        ("min = -0.5\nmax = 0.5", "min = -1e6\nmax = 1e6"),
        ("min = -0.5\nmax = 0.5", "min = -1e-6\nmax = 1e-6"),
        ("sample_period = 0.01", "sample_period = 1e-6"),
        ("sample_period = 0.01", "sample_period = 86400.0"),
    ] {
        PlantInterface::from_toml(&base.replacen(from, to, 1)).unwrap().learner_config().unwrap();
    }
    let dir = std::env::temp_dir();
    assert!(plant_interface::read_text(&dir).unwrap_err().contains("it is a directory, not an interface file"));
}

/// The learner at the ends of the accepted scales and limits: a linear plant given in units of
/// its states `k` times the pendubot's and of its actuator `ku` times, with the scales and limits
/// rescaled alike, trains with finite values throughout and balances as at unit scale.
#[test]
fn the_ends_of_the_accepted_scales_and_limits_train_as_at_unit_scale() {
    let base = std::fs::read_to_string(root().join("interfaces/pendubot.toml")).unwrap();
    let failures = |k: f64, ku: f64| {
        let text = base
            .replace("scale = 0.6981317007977318 # 40 deg", &format!("scale = {:e}", 0.6981317007977318 * k))
            .replace("scale = 4.1887902047863905 # 240 deg/s", &format!("scale = {:e}", 4.1887902047863905 * k))
            .replace("scale = 0.20943951023931956 # 12 deg", &format!("scale = {:e}", 0.20943951023931956 * k))
            .replace("scale = 4.1887902047863905\n", &format!("scale = {:e}\n", 4.1887902047863905 * k))
            .replace("min = -0.5\nmax = 0.5", &format!("min = {:e}\nmax = {:e}", -0.5 * ku, 0.5 * ku));
        let cfg = PlantInterface::from_toml(&text).unwrap().learner_config().unwrap();
        let mut learner = learners::AnyLearner::new(cfg).unwrap();
        let mut x: [f64; 4] = [0.01, 0.0, -0.02, 0.0];
        let mut failures = 0;
        for t in 0..4000 {
            let r = if x.iter().any(|v| v.abs() > 0.5) { -1.0 } else { 0.0 };
            let report = learner.step(&x.map(|v| v * k), r);
            assert!(report.tau.is_finite() && report.j.is_finite(), "k = {k:e}, ku = {ku:e}, step {t}: {report:?}");
            assert!(!report.diverged, "k = {k:e}, ku = {ku:e}, step {t}");
            if r < 0.0 {
                failures += 1;
                x = [0.01 * (t as f64).sin(), 0.0, -0.01, 0.0];
                continue;
            }
            let tau = report.tau / ku;
            x = [
                x[0] + 0.01 * x[1],
                x[1] + 0.3 * x[0] - 0.2 * x[2] + 0.5 * tau,
                x[2] + 0.01 * x[3],
                x[3] - 0.4 * x[0] + 0.6 * x[2] - 0.7 * tau,
            ];
        }
        failures
    };
    let at_one = failures(1.0, 1.0);
    assert!(at_one < 5, "{at_one} failures at unit scale");
    // The pendubot's scales run from 0.21 to 4.19: these put the smallest at the range's low end
    // and the largest at its high end; the limits of 0.5 at either end of theirs.
    let (lo, hi) = plant_interface::SCALE_RANGE;
    let ends = [(lo / 0.20943951023931956, 1.0), (hi / 4.1887902047863905, 1.0)];
    let (lo, hi) = plant_interface::ACTUATOR_LIMIT_RANGE;
    let limits = [(1.0, lo / 0.5), (1.0, hi / 0.5)];
    for (k, ku) in ends.into_iter().chain(limits) {
        let got = failures(k, ku);
        assert!(got <= at_one + 2, "k = {k:e}, ku = {ku:e}: {got} failures, {at_one} at unit scale");
    }
}
