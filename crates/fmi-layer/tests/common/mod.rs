//! What the call-state tests share: the exported FMI functions of a test binary by name, the
//! codes of a test model's `misbehaviour` parameter, and the model as fmi-conformance drives it.

use fmi_conformance::{Description, Fmu, Misbehaviour, layer_deviations};

/// The values of a test model's Integer parameter `misbehaviour`: behave, or make the next step
/// or update discard, fail or panic.
pub const NONE: i32 = 0;
pub const DISCARD: i32 = 1;
pub const ERROR: i32 = 2;
pub const PANIC: i32 = 3;

/// The test model of this binary (its model description `xml`, its functions through `resolve`)
/// as fmi-conformance drives it, misbehaving through `misbehaviour` and allowed the layer's
/// documented departures. The model's panics on request are caught at the boundary; they are kept
/// out of the test output.
pub fn conformance_fmu(xml: &str, resolve: fn(&str) -> Option<*const std::ffi::c_void>) -> Fmu<'static> {
    let default = std::panic::take_hook();
    std::panic::set_hook(Box::new(move |info| {
        if !info.to_string().contains("on request") {
            default(info)
        }
    }));
    Fmu {
        description: Description::parse(xml).unwrap(),
        resolve: Box::new(resolve),
        resources: None,
        misbehaviour: Some(Misbehaviour {
            variable: "misbehaviour".into(),
            discard: Some(DISCARD.into()),
            error: Some(ERROR.into()),
            panic: Some(PANIC.into()),
            normal: NONE.into(),
        }),
        deviations: layer_deviations(),
    }
}

/// `fn resolve(name) -> Option<*const c_void>`: the functions `fmi_layer::export_fmi2!` and
/// `fmi_layer::export_fmi3!` exported into the calling test binary, by their C names.
macro_rules! resolver {
    () => {
        resolver! {
            fmi2_exports: [
                fmi2GetTypesPlatform, fmi2GetVersion, fmi2SetDebugLogging, fmi2Instantiate, fmi2FreeInstance,
                fmi2SetupExperiment, fmi2EnterInitializationMode, fmi2ExitInitializationMode, fmi2Terminate, fmi2Reset,
                fmi2GetReal, fmi2GetInteger, fmi2GetBoolean, fmi2GetString, fmi2SetReal, fmi2SetInteger, fmi2SetBoolean,
                fmi2SetString, fmi2GetFMUstate, fmi2SetFMUstate, fmi2FreeFMUstate, fmi2SerializedFMUstateSize,
                fmi2SerializeFMUstate, fmi2DeSerializeFMUstate, fmi2GetDirectionalDerivative, fmi2SetRealInputDerivatives,
                fmi2GetRealOutputDerivatives, fmi2DoStep, fmi2CancelStep, fmi2EnterEventMode, fmi2NewDiscreteStates,
                fmi2EnterContinuousTimeMode, fmi2CompletedIntegratorStep, fmi2SetTime, fmi2SetContinuousStates,
                fmi2GetDerivatives, fmi2GetEventIndicators, fmi2GetContinuousStates, fmi2GetNominalsOfContinuousStates,
                fmi2GetStatus, fmi2GetRealStatus, fmi2GetIntegerStatus, fmi2GetBooleanStatus, fmi2GetStringStatus,
            ]
            fmi3_exports: [
                fmi3GetFloat32, fmi3SetFloat32, fmi3GetInt8, fmi3SetInt8, fmi3GetUInt8, fmi3SetUInt8, fmi3GetInt16,
                fmi3SetInt16, fmi3GetUInt16, fmi3SetUInt16, fmi3GetUInt32, fmi3SetUInt32, fmi3GetUInt64, fmi3SetUInt64,
                fmi3GetBinary, fmi3SetBinary, fmi3GetClock, fmi3SetClock, fmi3GetNumberOfVariableDependencies,
                fmi3GetVariableDependencies, fmi3EnterConfigurationMode, fmi3ExitConfigurationMode, fmi3GetIntervalDecimal,
                fmi3GetIntervalFraction, fmi3GetShiftDecimal, fmi3GetShiftFraction, fmi3SetIntervalDecimal,
                fmi3SetIntervalFraction, fmi3SetShiftDecimal, fmi3SetShiftFraction, fmi3EvaluateDiscreteStates,
                fmi3EnterStepMode, fmi3GetOutputDerivatives, fmi3ActivateModelPartition, fmi3GetVersion,
                fmi3SetDebugLogging, fmi3InstantiateModelExchange, fmi3InstantiateCoSimulation,
                fmi3InstantiateScheduledExecution, fmi3FreeInstance, fmi3EnterInitializationMode,
                fmi3ExitInitializationMode, fmi3EnterEventMode, fmi3Terminate, fmi3Reset, fmi3GetFloat64, fmi3SetFloat64,
                fmi3GetInt32, fmi3SetInt32, fmi3GetInt64, fmi3SetInt64, fmi3GetBoolean, fmi3SetBoolean, fmi3GetString,
                fmi3SetString, fmi3GetFMUState, fmi3SetFMUState, fmi3FreeFMUState, fmi3SerializedFMUStateSize,
                fmi3SerializeFMUState, fmi3DeserializeFMUState, fmi3GetDirectionalDerivative, fmi3GetAdjointDerivative,
                fmi3UpdateDiscreteStates, fmi3EnterContinuousTimeMode, fmi3CompletedIntegratorStep, fmi3SetTime,
                fmi3SetContinuousStates, fmi3GetContinuousStateDerivatives, fmi3GetEventIndicators, fmi3GetContinuousStates,
                fmi3GetNominalsOfContinuousStates, fmi3GetNumberOfEventIndicators, fmi3GetNumberOfContinuousStates,
                fmi3DoStep,
            ]
        }
    };
    ($($module:ident: [$($f:ident),* $(,)?])*) => {
        fn resolve(name: &str) -> Option<*const std::ffi::c_void> {
            match name {
                $($(stringify!($f) => Some($module::$f as *const () as *const std::ffi::c_void),)*)*
                _ => None,
            }
        }
    };
}
