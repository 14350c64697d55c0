//! Logging through the host's fmi2CallbackLogger, with log categories and status folding.

use std::cell::Cell;
use std::ffi::CString;

use crate::types::{Fmi2CallbackFunctions, Fmi2Status};

/// The categories every FMU of this layer declares, in modelDescription.xml order, before the
/// model's own.
pub const LAYER_CATEGORIES: &[(&str, &str)] = &[
    ("logEvents", "Initialization, trial starts and ends, termination, saved and restored states"),
    ("logStatusWarning", "Messages of calls that return fmi2Warning"),
    ("logStatusDiscard", "Messages of calls that return fmi2Discard"),
    ("logStatusError", "Messages of calls that return fmi2Error: what was wrong and how to fix it"),
    ("logStatusFatal", "Messages of calls that return fmi2Fatal"),
    ("logAll", "Every category above and the model's own"),
];

pub const EVENTS: &str = "logEvents";
const ALL: &str = "logAll";

/// Categories that stay on when the host instantiates with loggingOn = false: a rejected call must
/// always be able to say why.
const ALWAYS_ON: &[&str] = &["logStatusError", "logStatusFatal"];

fn status_category(status: Fmi2Status) -> &'static str {
    match status {
        Fmi2Status::Warning => "logStatusWarning",
        Fmi2Status::Discard => "logStatusDiscard",
        Fmi2Status::Error => "logStatusError",
        Fmi2Status::Fatal => "logStatusFatal",
        Fmi2Status::Ok | Fmi2Status::Pending => EVENTS,
    }
}

/// The host's logger and this instance's category switches.
pub struct Logger {
    callbacks: Fmi2CallbackFunctions,
    instance_name: CString,
    categories: Vec<(&'static str, CString, bool)>,
}

/// A C string of any message: an interior NUL would cut the message short, so it is spelled out.
pub fn c_string(text: &str) -> CString {
    CString::new(text.replace('\0', "\\0")).expect("NULs were replaced")
}

impl Logger {
    pub fn new(
        callbacks: Fmi2CallbackFunctions,
        instance_name: &str,
        model_categories: &[(&'static str, &'static str)],
        logging_on: bool,
    ) -> Self {
        let categories = LAYER_CATEGORIES
            .iter()
            .chain(model_categories)
            .filter(|(name, _)| *name != ALL)
            .map(|(name, _)| (*name, c_string(name), logging_on || ALWAYS_ON.contains(name)))
            .collect();
        Self { callbacks, instance_name: c_string(instance_name), categories }
    }

    /// fmi2SetDebugLogging: with no categories, switches all of them; otherwise the named ones.
    /// An unknown name rejects the whole call and changes nothing.
    pub fn set_debug_logging(&mut self, on: bool, names: &[String]) -> Result<(), String> {
        if let Some(unknown) =
            names.iter().find(|n| n.as_str() != ALL && !self.categories.iter().any(|(c, _, _)| c == n))
        {
            let known: Vec<&str> = self.categories.iter().map(|(c, _, _)| *c).chain([ALL]).collect();
            return Err(format!("unknown log category '{unknown}'; this FMU declares: {}", known.join(", ")));
        }
        for (name, _, enabled) in &mut self.categories {
            if names.is_empty() || names.iter().any(|n| n == name || n == ALL) {
                *enabled = on;
            }
        }
        Ok(())
    }

    pub fn enabled(&self, category: &str) -> bool {
        self.categories.iter().any(|(c, _, on)| *on && *c == category)
    }

    /// Sends one message. The format is always "%s", so a '%' in a message is printed, not parsed.
    pub fn send(&self, status: Fmi2Status, category: &str, message: &str) {
        let Some(logger) = self.callbacks.logger else { return };
        let Some((_, c_category, true)) = self.categories.iter().find(|(c, _, _)| *c == category) else { return };
        let message = c_string(message);
        // SAFETY: the host gave this function pointer for exactly this call signature; every
        // string argument is a valid NUL-terminated string that outlives the call.
        unsafe {
            logger(
                self.callbacks.component_environment,
                self.instance_name.as_ptr(),
                status as i32,
                c_category.as_ptr(),
                c"%s".as_ptr(),
                message.as_ptr(),
            );
        }
    }
}

/// The log of one FMI call: it sends messages and remembers the worst status it reported, which
/// becomes the call's return status (status folding).
pub struct Log<'a> {
    logger: &'a Logger,
    function: &'static str,
    worst: Cell<Fmi2Status>,
}

impl<'a> Log<'a> {
    pub fn new(logger: &'a Logger, function: &'static str) -> Self {
        Self { logger, function, worst: Cell::new(Fmi2Status::Ok) }
    }

    /// The worst status reported in this call so far.
    pub fn status(&self) -> Fmi2Status {
        self.worst.get()
    }

    /// Reports `message` with `status` in the category for that status.
    pub fn report(&self, status: Fmi2Status, message: &str) {
        self.worst.set(self.worst.get().fold(status));
        self.logger.send(status, status_category(status), &format!("{}: {message}", self.function));
    }

    /// An informational event (logEvents); does not change the status.
    pub fn event(&self, message: &str) {
        self.logger.send(Fmi2Status::Ok, EVENTS, message);
    }

    pub fn warning(&self, message: &str) {
        self.report(Fmi2Status::Warning, message);
    }

    pub fn error(&self, message: &str) -> Fmi2Status {
        self.report(Fmi2Status::Error, message);
        Fmi2Status::Error
    }

    pub fn enabled(&self, category: &str) -> bool {
        self.logger.enabled(category)
    }
}
