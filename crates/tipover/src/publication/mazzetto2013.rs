//! The reference publication's study: Mazzetto, Bietresato, Vidoni (2013),
//! *Development of a dynamic stability simulator for articulated and
//! conventional tractors useful for real-time safety devices*, Applied
//! Mechanics and Materials 394, 546-553. Its Table 4 gives SI_roll at
//! phi = 90 and 270 degrees on slopes of 10 to 40 degrees, r = 5 m.
//!
//! The published values themselves are kept, as printed, with the golden
//! tests (`golden/mazzetto2013/`), not in the library.

use crate::ground::GroundError;
use crate::publication::paper_index::{PaperError, PaperSetup};
use crate::scenarios::circle::{CircleError, CircleSetup};
use crate::vehicle::Vehicle;

const fn deg(x: f64) -> f64 {
    x * core::f64::consts::PI / 180.0
}

/// Radius of the rear axle centre's circle, m.
pub const RADIUS_M: f64 = 5.0;
/// Angular positions of Table 4: the lowest and the highest point of the circle, rad.
pub const PHIS_RAD: [f64; 2] = [deg(90.0), deg(270.0)];
/// Slopes of Table 4, rad.
pub const SLOPES_RAD: [f64; 4] = [deg(10.0), deg(20.0), deg(30.0), deg(40.0)];

/// Number of cells in Table 4: two tractors, two positions, four slopes.
pub const TABLE4_CELLS: usize = 16;

/// One cell of Table 4 as tipover computes it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Table4Cell {
    /// Which tractor: `"articulated"` or `"conventional"`.
    pub tractor: &'static str,
    /// Angular position, rad.
    pub phi_rad: f64,
    /// Slope, rad.
    pub slope_rad: f64,
    /// SI_roll with the publication's construction, percent.
    pub si_roll_paper: f64,
    /// SI_roll with the physical index, percent.
    pub si_roll_physical: f64,
}

/// Why Table 4 could not be computed.
#[derive(Clone, Copy, Debug, PartialEq, thiserror::Error)]
pub enum Table4Error {
    /// Setting up the paper construction failed.
    #[error("paper index: {0}")]
    Paper(#[from] PaperError),
    /// A point could not be evaluated.
    #[error("physical index: {0}")]
    Circle(#[from] CircleError),
    /// A slope is out of range.
    #[error("paper index: {0}")]
    Ground(#[from] GroundError),
    /// The vehicles were given in the wrong order.
    #[error("expected an articulated and a conventional tractor, in that order")]
    WrongKinds,
}

/// Table 4 for the two tractors: articulated first, then conventional; for
/// each, phi = 90 then 270 degrees; for each, slopes ascending.
pub fn table4(
    articulated: &Vehicle,
    conventional: &Vehicle,
) -> Result<[Table4Cell; TABLE4_CELLS], Table4Error> {
    if !(matches!(articulated, Vehicle::Articulated(_))
        && matches!(conventional, Vehicle::Conventional(_)))
    {
        return Err(Table4Error::WrongKinds);
    }
    let mut cells = [Table4Cell {
        tractor: "",
        phi_rad: 0.0,
        slope_rad: 0.0,
        si_roll_paper: 0.0,
        si_roll_physical: 0.0,
    }; TABLE4_CELLS];
    let mut i = 0;
    for vehicle in [articulated, conventional] {
        let paper = PaperSetup::new(vehicle, RADIUS_M)?;
        let physical = CircleSetup::new(vehicle, RADIUS_M)?;
        for phi_rad in PHIS_RAD {
            for slope_rad in SLOPES_RAD {
                cells[i] = Table4Cell {
                    tractor: vehicle.kind_name(),
                    phi_rad,
                    slope_rad,
                    si_roll_paper: paper.evaluate(slope_rad, phi_rad)?.si_roll,
                    si_roll_physical: physical.evaluate(slope_rad, phi_rad)?.si_roll,
                };
                i += 1;
            }
        }
    }
    Ok(cells)
}
