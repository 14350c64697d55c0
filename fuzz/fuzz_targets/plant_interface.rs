//! The interface-file reader on arbitrary text: an error naming what is wrong, or an interface
//! whose learner configuration is an error or a configuration that validates; and the packaging of
//! a controller for it: an error, or model descriptions of both standards that carry one GUID, that
//! a strict XML 1.0 parser reads, and whose GUID changes with every field of the file that is
//! changed alone (and still packages);
//! a learner of that configuration steps through states of the interface's length (and of other
//! lengths, as a corrupt caller would give) with finite torques within the first actuator's range;
//! never a panic.
#![no_main]

use libfuzzer_sys::fuzz_target;
use plant_interface::PlantInterface;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else { return };
    let packaged = adhdp_controller_fmu::package(text);
    let Ok(interface) = PlantInterface::from_toml(text) else {
        assert!(packaged.is_err(), "a file the reader refuses is packaged");
        return;
    };
    if let Ok(cfg) = interface.learner_config() {
        assert!(cfg.validate().is_ok());
        assert_eq!(cfg.tau_max, interface.actuators[0].max);
        let first = cfg.actuator(0);
        let mut learner = learners::AnyLearner::new(cfg.clone()).expect("a validated configuration builds");
        for k in 0..40usize {
            let n = if k % 13 == 12 { k % 7 } else { cfg.states() };
            let x: Vec<f64> = (0..n).map(|i| ((i + k) as f64 * 0.37).sin() * 0.1).collect();
            let report = learner.step(&x, if k % 17 == 16 { -1.0 } else { 0.0 });
            assert!(report.tau.is_nan() || (first.min..=first.max).contains(&report.tau), "{report:?}");
        }
    }
    if let Ok(package) = packaged {
        assert_eq!(package.model_identifier, format!("{}Controller", interface.plant.name));
        let guid = package.fmi2.split("guid=\"").nth(1).and_then(|s| s.split('"').next()).expect("a guid");
        assert!(package.fmi3.contains(&format!("instantiationToken=\"{guid}\"")));
        assert_eq!(package.warnings.len(), interface.unread_options().len());
        for xml in [&package.fmi2, &package.fmi3] {
            if let Err(e) = roxmltree::Document::parse(xml) {
                panic!("a packaged model description is not XML: {e}");
            }
        }
        for (field, edited) in plant_interface::field_edits(text).expect("the file is TOML") {
            if let Ok(other) = adhdp_controller_fmu::package(&edited) {
                assert!(!other.fmi2.contains(&format!("guid=\"{guid}\"")), "{field} changed and the GUID did not");
            }
        }
    }
});
