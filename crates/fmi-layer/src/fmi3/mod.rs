//! The FMI 3.0 front end: its C types, the bodies of the functions it does not share with FMI 2.0
//! and their export.

pub mod types;
