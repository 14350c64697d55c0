//! fmi2DeSerializeFMUstate's parser on arbitrary bytes, for the controller FMU's model (the
//! largest state): it must return an error or a state, never panic, and an accepted state must
//! serialize back to the same bytes.
#![no_main]

use std::sync::OnceLock;

use adhdp_controller_fmu::ControllerSlave;
use fmi_layer::state;
use libfuzzer_sys::fuzz_target;

static GUID: OnceLock<String> = OnceLock::new();

fuzz_target!(|data: &[u8]| {
    let guid = GUID.get_or_init(fmi_layer::description::guid::<ControllerSlave>);
    if let Ok(snapshot) = state::deserialize::<ControllerSlave>(data, guid) {
        assert_eq!(state::serialize(&snapshot, guid), data);
    }
});
