//! ADHDPController.fmu: the learning controller ([`learning_controller::ControllerSlave`]) exported
//! through the FMI layer's FMI 2.0 and FMI 3.0 Co-Simulation interfaces. The same library is every
//! controller packaged for a plant interface file (docs/own-plant.md).

pub use learning_controller::*;

fmi_layer::export_fmi2!(ControllerSlave);
fmi_layer::export_fmi3!(ControllerSlave);

#[cfg(test)]
fmi_layer::model_test!(ControllerSlave, "ADHDPController", "controller-fmu");
