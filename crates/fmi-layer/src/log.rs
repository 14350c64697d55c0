//! Logging through the host's logger, with log categories and status folding. The host's
//! callback has its standard's shape (FMI 2.0's fmi2CallbackLogger, FMI 3.0's
//! fmi3LogMessageCallback): each front end implements [`LogSink`] for it.

use std::cell::Cell;
use std::ffi::{CStr, CString};

use crate::status::Status;

/// The categories every FMU of this layer declares, in modelDescription.xml order, before the
/// model's own.
pub const LAYER_CATEGORIES: &[(&str, &str)] = &[
    ("logEvents", "Initialization, trial starts and ends, termination, saved and restored states"),
    ("logStatusWarning", "Messages of calls that return a Warning status"),
    ("logStatusDiscard", "Messages of calls that return a Discard status"),
    ("logStatusError", "Messages of calls that return an Error status: what was wrong and how to fix it"),
    ("logStatusFatal", "Messages of calls that return a Fatal status"),
    ("logAll", "Every category above and the model's own"),
];

pub const EVENTS: &str = "logEvents";
const ALL: &str = "logAll";

/// Categories that stay on when the host instantiates with loggingOn = false: a rejected call must
/// always be able to say why.
const ALWAYS_ON: &[&str] = &["logStatusError", "logStatusFatal"];

fn status_category(status: Status) -> &'static str {
    match status {
        Status::Warning => "logStatusWarning",
        Status::Discard => "logStatusDiscard",
        Status::Error => "logStatusError",
        Status::Fatal => "logStatusFatal",
        Status::Ok | Status::Pending => EVENTS,
    }
}

/// Where messages go: the callback the host gave at instantiation, called in its standard's way.
pub trait LogSink {
    /// Passes one message of `status` in `category` from the instance `instance_name` to the host.
    fn send(&self, status: Status, instance_name: &CStr, category: &CStr, message: &CStr);
}

/// The host's logger and this instance's category switches.
pub struct Logger {
    sink: Box<dyn LogSink>,
    instance_name: CString,
    categories: Vec<(&'static str, CString, bool)>,
}

/// A C string of any message: an interior NUL would cut the message short, so it is spelled out.
pub fn c_string(text: &str) -> CString {
    CString::new(text.replace('\0', "\\0")).expect("NULs were replaced")
}

impl Logger {
    pub fn new(
        sink: Box<dyn LogSink>,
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
        Self { sink, instance_name: c_string(instance_name), categories }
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

    /// Sends one message, if its category is on.
    pub fn send(&self, status: Status, category: &str, message: &str) {
        let Some((_, c_category, true)) = self.categories.iter().find(|(c, _, _)| *c == category) else { return };
        self.sink.send(status, &self.instance_name, c_category, &c_string(message));
    }
}

/// The log of one FMI call: it sends messages and remembers the worst status it reported, which
/// becomes the call's return status (status folding).
pub struct Log<'a> {
    logger: &'a Logger,
    function: &'static str,
    worst: Cell<Status>,
}

impl<'a> Log<'a> {
    pub fn new(logger: &'a Logger, function: &'static str) -> Self {
        Self { logger, function, worst: Cell::new(Status::Ok) }
    }

    /// The worst status reported in this call so far.
    pub fn status(&self) -> Status {
        self.worst.get()
    }

    /// Reports `message` with `status` in the category for that status.
    pub fn report(&self, status: Status, message: &str) {
        self.worst.set(self.worst.get().fold(status));
        self.logger.send(status, status_category(status), &format!("{}: {message}", self.function));
    }

    /// An informational event (logEvents); does not change the status.
    pub fn event(&self, message: &str) {
        self.logger.send(Status::Ok, EVENTS, message);
    }

    pub fn warning(&self, message: &str) {
        self.report(Status::Warning, message);
    }

    pub fn error(&self, message: &str) -> Status {
        self.report(Status::Error, message);
        Status::Error
    }

    pub fn enabled(&self, category: &str) -> bool {
        self.logger.enabled(category)
    }
}
