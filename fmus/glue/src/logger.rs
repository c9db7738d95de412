//! The logMessage callback of one FMU instance.

use fmi_sys::fmi3 as c;
use std::ffi::CString;

/// Log categories declared in modelDescription.xml: (name, description).
pub const CATEGORIES: &[(&str, &str)] = &[
    (
        "logStatusError",
        "Calls that return fmi3Error, with the reason",
    ),
    (
        "logEvents",
        "Life-cycle calls and steps (only when logging is on)",
    ),
];

/// Where an instance's messages go. Errors are always reported when a
/// callback was given; other messages only while logging is on.
pub struct Logger {
    callback: c::fmi3LogMessageCallback,
    environment: c::fmi3InstanceEnvironment,
    logging_on: bool,
}

// The environment pointer is only handed back to the importer's callback.
unsafe impl Send for Logger {}

fn c_string(s: &str) -> CString {
    CString::new(s.replace('\0', " ")).unwrap_or_default()
}

impl Logger {
    pub fn new(
        callback: c::fmi3LogMessageCallback,
        environment: c::fmi3InstanceEnvironment,
        logging_on: bool,
    ) -> Self {
        Self {
            callback,
            environment,
            logging_on,
        }
    }

    /// A logger that reports nothing.
    pub fn silent() -> Self {
        Self::new(None, std::ptr::null_mut(), false)
    }

    pub fn set_logging(&mut self, on: bool) {
        self.logging_on = on;
    }

    fn send(&self, status: c::fmi3Status, category: &str, message: &str) {
        if let Some(cb) = self.callback {
            let category = c_string(category);
            let message = c_string(message);
            // SAFETY: the importer gave this callback for this purpose; the
            // strings live until it returns.
            unsafe {
                cb(
                    self.environment,
                    status,
                    category.as_ptr(),
                    message.as_ptr(),
                )
            };
        }
    }

    /// Reports why a call returned fmi3Error.
    pub fn error(&self, message: &str) {
        self.send(c::fmi3Status_fmi3Error, "logStatusError", message);
    }

    /// Reports a life-cycle event (only while logging is on).
    pub fn event(&self, message: &str) {
        if self.logging_on {
            self.send(c::fmi3Status_fmi3OK, "logEvents", message);
        }
    }
}
