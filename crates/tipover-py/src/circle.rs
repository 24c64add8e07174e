//! The circle study (`tipover circle`) and its support polygon: the
//! request and the sweep are the application layer's; here the arguments
//! come in and the outputs go straight into numpy arrays, a row per slope
//! on rayon's threads.

use numpy::ndarray::{Array1, Ix2, Ix3};
use numpy::{IntoPyArray, PyArray1, PyArray2, PyArrayMethods};
use pyo3::exceptions::PyRuntimeError;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyTuple};
use rayon::prelude::*;
use tipover::support::stability::EdgeSide;
use tipover_app::circle::{
    radius as check_radius, CircleRequest, CircleSweep, Index, KernelRow, Needs, MAX_AXIS,
    MAX_CORE_POINTS, MAX_POINTS,
};
use tipover_app::codes;

use crate::{empty, floats, refused, value_error, Real, Vehicle};

/// Most failed points whose message is kept (the count is always given).
const MAX_FAILURE_MESSAGES: usize = 1000;

/// Failed points: (slope, phi in degrees, why).
type Failures = Vec<(f64, f64, String)>;

/// The outputs of one slope: slices of the numpy arrays.
struct RowOut<'a> {
    si_roll: &'a mut [f64],
    si_pitch: &'a mut [f64],
    margins: Option<(&'a mut [f64], &'a mut [f64])>,
    roll_edge: &'a mut [i8],
    pitch_edge: &'a mut [i8],
    support: &'a mut [i8],
    roll_part: &'a mut [i8],
    ok: &'a mut [bool],
    /// Loads (4 a point), LTR, friction demand.
    loads: Option<(&'a mut [f64], &'a mut [f64], &'a mut [f64])>,
}

/// `v` cut into `n` rows of `width` each, or `n` Nones without it.
fn rows_of<T>(v: Option<&mut [T]>, n: usize, width: usize) -> Vec<Option<&mut [T]>> {
    match v {
        Some(v) if width > 0 => v.chunks_mut(width).map(Some).collect(),
        _ => (0..n).map(|_| None).collect(),
    }
}

/// One slope's row: by the kernel where it applies and every value is
/// finite, else point by point. Returns the failed points' messages (at
/// most `MAX_FAILURE_MESSAGES`) and how many failed.
fn row(sweep: &CircleSweep<'_>, i: usize, needs: Needs, out: RowOut<'_>) -> (Failures, usize) {
    let RowOut {
        si_roll,
        si_pitch,
        mut margins,
        roll_edge,
        pitch_edge,
        support,
        roll_part,
        ok,
        mut loads,
    } = out;
    if loads.is_none() {
        let kernel = sweep.kernel_row(
            i,
            KernelRow {
                si_roll: &mut *si_roll,
                si_pitch: &mut *si_pitch,
                roll_edge: &mut *roll_edge,
                pitch_edge: &mut *pitch_edge,
                margins_deg: margins.as_mut().map(|(r, p)| (&mut **r, &mut **p)),
            },
        );
        if kernel == Some(true) {
            support.fill(codes::support(
                tipover::support::stability::SupportPhase::Rigid,
            ));
            roll_part.fill(codes::part(tipover::support::stability::RollPart::Whole));
            ok.fill(true);
            return (Vec::new(), 0);
        }
    }
    let mut failed = Vec::new();
    let mut n_failed = 0usize;
    for j in 0..si_roll.len() {
        match sweep.point(i, j, needs) {
            Ok(p) => {
                si_roll[j] = p.si_roll;
                si_pitch[j] = p.si_pitch;
                if let Some((r, q)) = margins.as_mut() {
                    r[j] = p.roll_margin_deg;
                    q[j] = p.pitch_margin_deg;
                }
                roll_edge[j] = codes::edge(p.roll_edge);
                pitch_edge[j] = codes::edge(p.pitch_edge);
                support[j] = codes::support(p.support);
                roll_part[j] = codes::part(p.roll_part);
                ok[j] = true;
                if let Some((l, ltr, demand)) = loads.as_mut() {
                    match p.loads {
                        Some(w) => {
                            l[4 * j..4 * j + 4].copy_from_slice(&w.normal_n);
                            ltr[j] = w.ltr;
                            demand[j] = w.friction_demand;
                        }
                        None => {
                            l[4 * j..4 * j + 4].fill(f64::NAN);
                            ltr[j] = f64::NAN;
                            demand[j] = f64::NAN;
                        }
                    }
                }
            }
            Err(e) => {
                n_failed += 1;
                if failed.len() < MAX_FAILURE_MESSAGES {
                    let r = sweep.request();
                    failed.push((r.slopes_deg()[i], r.phis_deg()[j], e));
                }
                si_roll[j] = f64::NAN;
                si_pitch[j] = f64::NAN;
                if let Some((r, q)) = margins.as_mut() {
                    r[j] = f64::NAN;
                    q[j] = f64::NAN;
                }
                roll_edge[j] = -1;
                pitch_edge[j] = -1;
                support[j] = -1;
                roll_part[j] = -1;
                ok[j] = false;
                if let Some((l, ltr, demand)) = loads.as_mut() {
                    l[4 * j..4 * j + 4].fill(f64::NAN);
                    ltr[j] = f64::NAN;
                    demand[j] = f64::NAN;
                }
            }
        }
    }
    (failed, n_failed)
}

/// The circle study (`tipover circle`): the rear axle centre runs
/// anticlockwise on a circle of `radius` m (at most 10 000) on a plane of
/// each slope in `slopes` (degrees, [0, 90)), at each angular position in
/// `phis` (degrees; 90 is the lowest point of the circle, 270 the
/// highest). `speed` (m/s, |v| <= 50) and `accel` (m/s^2, |a| <= 50)
/// add the centre of gravity's acceleration to gravity (physical index
/// only). `index` is `"physical"` or `"paper"` (the publication's
/// construction; margins stay physical).
///
/// Returns arrays of shape (len(slopes), len(phis)):
/// `si_roll`, `si_pitch` (percent, float64), `roll_margin_deg`,
/// `pitch_margin_deg` (degrees; with `margins=True`), `roll_edge`,
/// `pitch_edge` (codes into EDGE_NAMES), `support` (SUPPORT_NAMES),
/// `roll_part` (PART_NAMES), `ok` (bool: the point was computed; NaN
/// and -1 where not). With `loads=True` (the statics core's equilibrium
/// per point, about 50 us each): `loads_n` (len(slopes), len(phis), 4) in
/// N (rear left, rear right, front left, front right), `ltr` and
/// `friction_demand` (NaN where the vehicle has no static equilibrium).
/// Also the steering used (`steer_left_deg`, `steer_right_deg`,
/// `articulation_deg`), `n_failed` and `failures`, a list of (slope,
/// phi, message) of the first 1000 failed points.
///
/// A rigid vehicle goes through the batch kernel (at most MAX_POINTS
/// points); a jointed or sprung one, or `loads=True`, through the statics
/// core point by point (at most MAX_CORE_POINTS).
#[pyfunction]
#[pyo3(signature = (vehicle, radius, slopes, phis, speed = Real(0.0), accel = Real(0.0), index = "physical", margins = true, loads = false))]
#[allow(clippy::too_many_arguments)]
fn circle<'py>(
    py: Python<'py>,
    vehicle: &Vehicle,
    radius: Real,
    slopes: &Bound<'py, PyAny>,
    phis: &Bound<'py, PyAny>,
    speed: Real,
    accel: Real,
    index: &str,
    margins: bool,
    loads: bool,
) -> PyResult<Bound<'py, PyDict>> {
    let index = Index::parse(index).map_err(refused)?;
    let request = CircleRequest::new(
        radius.0,
        floats(slopes, "slopes", MAX_AXIS)?,
        floats(phis, "phis", MAX_AXIS)?,
        index,
        speed.0,
        accel.0,
        None,
    )
    .map_err(refused)?;
    let file = &vehicle.file;
    let sweep = CircleSweep::new(file, &request).map_err(|e| {
        let e = e.to_string();
        match index {
            Index::Physical => value_error(format!("radius = {}: {e}", radius.0)),
            Index::Paper => value_error(format!("index = \"paper\": {e}")),
        }
    })?;
    let needs = Needs {
        margins,
        energy: false,
        loads,
    };
    if sweep.needs_core(needs) {
        request
            .check_points(
                MAX_CORE_POINTS,
                " for points on the statics core (a jointed or sprung vehicle, or loads=True)",
            )
            .map_err(refused)?;
    }
    let (ns, np_) = (request.slopes_deg().len(), request.phis_deg().len());
    let shape = [ns, np_];
    // numpy's own arrays: allocated by numpy (huge pages for large ones, a
    // MemoryError when it cannot), written once.
    let si_roll = empty::<f64, Ix2>(py, &shape)?;
    let si_pitch = empty::<f64, Ix2>(py, &shape)?;
    let margin_arrays = if margins {
        Some((
            empty::<f64, Ix2>(py, &shape)?,
            empty::<f64, Ix2>(py, &shape)?,
        ))
    } else {
        None
    };
    let roll_edge = empty::<i8, Ix2>(py, &shape)?;
    let pitch_edge = empty::<i8, Ix2>(py, &shape)?;
    let support = empty::<i8, Ix2>(py, &shape)?;
    let roll_part = empty::<i8, Ix2>(py, &shape)?;
    let ok = empty::<bool, Ix2>(py, &shape)?;
    let load_arrays = if loads {
        Some((
            empty::<f64, Ix3>(py, &[ns, np_, 4])?,
            empty::<f64, Ix2>(py, &shape)?,
            empty::<f64, Ix2>(py, &shape)?,
        ))
    } else {
        None
    };
    let results: Vec<(Failures, usize)> = {
        let mut w_roll = si_roll.readwrite();
        let mut w_pitch = si_pitch.readwrite();
        let mut w_margins = margin_arrays
            .as_ref()
            .map(|(a, b)| (a.readwrite(), b.readwrite()));
        let mut w_re = roll_edge.readwrite();
        let mut w_pe = pitch_edge.readwrite();
        let mut w_su = support.readwrite();
        let mut w_rp = roll_part.readwrite();
        let mut w_ok = ok.readwrite();
        let mut w_loads = load_arrays
            .as_ref()
            .map(|(a, b, c)| (a.readwrite(), b.readwrite(), c.readwrite()));
        let contiguous = |e| PyRuntimeError::new_err(format!("an output is not contiguous: {e}"));
        let (m_roll, m_pitch) = match w_margins.as_mut() {
            Some((a, b)) => (
                Some(a.as_slice_mut().map_err(contiguous)?),
                Some(b.as_slice_mut().map_err(contiguous)?),
            ),
            None => (None, None),
        };
        let (l_n, l_ltr, l_demand) = match w_loads.as_mut() {
            Some((a, b, c)) => (
                Some(a.as_slice_mut().map_err(contiguous)?),
                Some(b.as_slice_mut().map_err(contiguous)?),
                Some(c.as_slice_mut().map_err(contiguous)?),
            ),
            None => (None, None, None),
        };
        let rows: Vec<RowOut<'_>> =
            rows_of(Some(w_roll.as_slice_mut().map_err(contiguous)?), ns, np_)
                .into_iter()
                .zip(rows_of(
                    Some(w_pitch.as_slice_mut().map_err(contiguous)?),
                    ns,
                    np_,
                ))
                .zip(
                    rows_of(m_roll, ns, np_)
                        .into_iter()
                        .zip(rows_of(m_pitch, ns, np_)),
                )
                .zip(rows_of(
                    Some(w_re.as_slice_mut().map_err(contiguous)?),
                    ns,
                    np_,
                ))
                .zip(rows_of(
                    Some(w_pe.as_slice_mut().map_err(contiguous)?),
                    ns,
                    np_,
                ))
                .zip(rows_of(
                    Some(w_su.as_slice_mut().map_err(contiguous)?),
                    ns,
                    np_,
                ))
                .zip(rows_of(
                    Some(w_rp.as_slice_mut().map_err(contiguous)?),
                    ns,
                    np_,
                ))
                .zip(rows_of(
                    Some(w_ok.as_slice_mut().map_err(contiguous)?),
                    ns,
                    np_,
                ))
                .zip(
                    rows_of(l_n, ns, 4 * np_)
                        .into_iter()
                        .zip(rows_of(l_ltr, ns, np_))
                        .zip(rows_of(l_demand, ns, np_)),
                )
                .filter_map(
                    |((((((((a, b), (mr, mp)), re), pe), su), rp), k), ((l, t), d))| {
                        Some(RowOut {
                            si_roll: a?,
                            si_pitch: b?,
                            margins: mr.zip(mp),
                            roll_edge: re?,
                            pitch_edge: pe?,
                            support: su?,
                            roll_part: rp?,
                            ok: k?,
                            loads: match (l, t, d) {
                                (Some(l), Some(t), Some(d)) => Some((l, t, d)),
                                _ => None,
                            },
                        })
                    },
                )
                .collect();
        let sweep = &sweep;
        py.detach(move || {
            rows.into_par_iter()
                .enumerate()
                .map(|(i, out)| row(sweep, i, needs, out))
                .collect()
        })
    };
    let mut failures = Vec::new();
    let mut n_failed = 0usize;
    for (f, n) in results {
        n_failed += n;
        for x in f {
            if failures.len() < MAX_FAILURE_MESSAGES {
                failures.push(x);
            }
        }
    }
    let d = PyDict::new(py);
    d.set_item("si_roll", si_roll)?;
    d.set_item("si_pitch", si_pitch)?;
    if let Some((r, p)) = margin_arrays {
        d.set_item("roll_margin_deg", r)?;
        d.set_item("pitch_margin_deg", p)?;
    }
    d.set_item("roll_edge", roll_edge)?;
    d.set_item("pitch_edge", pitch_edge)?;
    d.set_item("support", support)?;
    d.set_item("roll_part", roll_part)?;
    d.set_item("ok", ok)?;
    if let Some((l, t, f)) = load_arrays {
        d.set_item("loads_n", l)?;
        d.set_item("ltr", t)?;
        d.set_item("friction_demand", f)?;
    }
    let (sl, sr, art) = sweep.steering_deg();
    d.set_item("steer_left_deg", sl)?;
    d.set_item("steer_right_deg", sr)?;
    d.set_item("articulation_deg", art)?;
    d.set_item("n_failed", n_failed)?;
    d.set_item("failures", failures)?;
    Ok(d)
}

/// The support polygon of the vehicle steered for the circle of `radius`
/// (m), in the rear body's frame (rear axle centre, x forward, y left, m):
/// what the circle study's closed form works with.
#[pyfunction]
#[pyo3(signature = (vehicle, radius, index = "physical"))]
fn circle_support<'py>(
    py: Python<'py>,
    vehicle: &Vehicle,
    radius: Real,
    index: &str,
) -> PyResult<Bound<'py, PyDict>> {
    use tipover::publication::paper_index::PaperSetup;
    use tipover::scenarios::circle::CircleSetup;
    let radius = check_radius(radius.0).map_err(refused)?;
    let v = &vehicle.file;
    let steering = match Index::parse(index).map_err(refused)? {
        Index::Physical => v
            .vehicle
            .steady_turn(radius)
            .map_err(|e| value_error(format!("radius = {radius}: {e}")))?,
        Index::Paper => PaperSetup::new(&v.vehicle, radius)
            .map_err(|e| value_error(format!("index = \"paper\": {e}")))?
            .steering(),
    };
    let setup = CircleSetup::with_contacts(&v.vehicle, radius, steering, &v.contacts)
        .map_err(|e| value_error(format!("{}: {e}", v.name)))?;
    let s = setup.support();
    let cg = s.cg_m();
    let vertices: Vec<[f64; 2]> = s.polygon().vertices().iter().map(|p| [p.x, p.y]).collect();
    let edges: Vec<_> = s.polygon().edges().collect();
    let pairs = |f: &dyn Fn(&tipover::geometry::support_polygon::Edge) -> [f64; 2]| {
        let rows: Vec<Vec<f64>> = edges.iter().map(|e| f(e).to_vec()).collect();
        PyArray2::from_vec2(py, &rows).map_err(|e| PyRuntimeError::new_err(e.to_string()))
    };
    let d = PyDict::new(py);
    let vertex_rows: Vec<Vec<f64>> = vertices.iter().map(|v| v.to_vec()).collect();
    d.set_item(
        "vertices_m",
        PyArray2::from_vec2(py, &vertex_rows)
            .map_err(|e| PyRuntimeError::new_err(e.to_string()))?,
    )?;
    d.set_item("edge_start_m", pairs(&|e| [e.start.x, e.start.y])?)?;
    d.set_item("edge_inward", pairs(&|e| [e.inward.x, e.inward.y])?)?;
    d.set_item(
        "edge_d0_m",
        Array1::from_iter(edges.iter().map(|e| e.distance_m(cg.truncate()))).into_pyarray(py),
    )?;
    d.set_item(
        "edge_side",
        PyArray1::from_iter(
            py,
            edges
                .iter()
                .map(|e| codes::edge(EdgeSide::classify(e.inward, s.longitudinal()))),
        ),
    )?;
    d.set_item("cg_m", PyTuple::new(py, [cg.x, cg.y, cg.z])?)?;
    d.set_item("rigid", setup.evaluator().rigid_support().is_some())?;
    Ok(d)
}

pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(circle, m)?)?;
    m.add_function(wrap_pyfunction!(circle_support, m)?)?;
    m.add("MAX_POINTS", MAX_POINTS)?;
    m.add("MAX_CORE_POINTS", MAX_CORE_POINTS)?;
    Ok(())
}
