//! The interface-file reader on arbitrary text: an error naming what is wrong, or an interface
//! whose learner configuration is an error or a configuration that validates; never a panic.
#![no_main]

use libfuzzer_sys::fuzz_target;
use plant_interface::PlantInterface;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else { return };
    let Ok(interface) = PlantInterface::from_toml(text) else { return };
    if let Ok(cfg) = interface.learner_config() {
        assert!(cfg.validate().is_ok());
        assert_eq!(cfg.tau_max, interface.actuators[0].max);
    }
});
