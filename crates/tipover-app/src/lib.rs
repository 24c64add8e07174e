//! # tipover-app
//!
//! The application layer between the `tipover` library and its front ends
//! (the `tipover` command line and the Python package): each request checks
//! its own limits when it is built, and each computation a front end offers
//! is written here once. A front end turns its arguments into a request,
//! runs it, and formats what comes back: no limit, check, message or output
//! row is written in a front end.
//!
//! - [`error`]: the error of a request that is out of its limits, naming
//!   the argument as each front end spells it.
//! - [`vehicle`]: vehicle files read with their size limit.
//! - [`codes`]: the names of edges, supports, parts, outcomes, tyres and
//!   levels, and their small-integer codes.
//! - [`check`]: the test-station procedures' requests and their reports.
//! - [`circle`]: the circle study's request and its sweep (the batch
//!   kernel for a rigid vehicle, the statics core point by point otherwise).
//! - [`tilt`], [`platform`]: the stability map and the tilting platform.
//! - [`study`]: SI_roll over a grid of slopes and positions with either
//!   index, its minima and the critical slope (figures and the report).
//! - [`report`]: what the report says about one vehicle, and the page of
//!   the test-station procedures.
//! - [`publication`]: the publication's study, Table 4, with the published
//!   values (application code: a fixed grid and its golden data).
//! - [`monitor`]: the monitor's settings and its output row.
//! - [`dynamic`]: the dynamic model's runs, their rows and summary, and
//!   critical-height tables.
//! - [`terrain`]: path and risk-map requests, the vehicle readied for
//!   terrain, a path's output row.
//!
//! Everything is SI inside; degrees and percent are in the requests'
//! arguments and the rows, as the front ends show them.
#![deny(missing_docs)]

pub mod check;
pub mod circle;
pub mod codes;
pub mod dynamic;
pub mod error;
pub mod monitor;
pub mod platform;
pub mod publication;
pub mod report;
pub mod study;
pub mod terrain;
pub mod tilt;
pub mod vehicle;

pub use error::{Arg, RequestError};

/// A number as given, for an error message: plain when of ordinary size,
/// in exponent form when very large or small (1e200, not 201 digits).
pub fn shown(x: f64) -> String {
    let a = x.abs();
    if a == 0.0 || (1e-4..1e9).contains(&a) || !a.is_finite() {
        format!("{x}")
    } else {
        format!("{x:e}")
    }
}

#[cfg(test)]
mod tests {
    #[test]
    fn numbers_in_messages_stay_short() {
        assert_eq!(super::shown(1e200), "1e200");
        assert_eq!(super::shown(1e-300), "1e-300");
        assert_eq!(super::shown(2.5), "2.5");
        assert_eq!(super::shown(-50.0), "-50");
        assert_eq!(super::shown(f64::NAN), "NaN");
    }
}
