//! What the project's FMUs share beyond the generic FMI layer: what they say of themselves, the
//! unit catalogue, the model of every plant FMU ([`PlantSlave`], from a [`PlantDeclaration`]) and
//! the plants' trial events under Model Exchange.

mod events;
mod info;
mod plant;

pub use events::{DEFAULT_RESTART_DELAY, TrialEvent, TrialEvents};
pub use fmi_layer::DefaultExperiment;
pub use info::{model_info, units};
pub use plant::{ConfigOf, Margin, PlantDeclaration, PlantSlave, PlantVariable, StateSignal};
