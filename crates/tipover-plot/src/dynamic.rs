//! Figures of the dynamic model (MODEL section 11): a run's roll, joint
//! angle and load transfer against time ([`DynamicResponse`]), its wheel
//! loads against time ([`WheelLoadsTime`]), and critical heights against
//! slope, one curve per speed ([`CriticalHeights`]).

use plotters::coord::types::RangedCoordf64;
use plotters::coord::Shift;
use plotters::prelude::*;

use crate::key::{self, Symbol};
use crate::{all_finite, bad, text, Drawn, Figure, PlotError, FONT, SERIES};

/// Width of the legend's area on the right, px.
const KEY_AREA_PX: u32 = 250;

/// A run against time: roll (relative to the ground and to the true
/// vertical), the joint's angle, and the lateral load transfer of each
/// axle and of the whole, with the events as vertical lines.
#[derive(Clone, Debug, PartialEq)]
pub struct DynamicResponse {
    title: String,
    t_s: Vec<f64>,
    roll_deg: Vec<f64>,
    world_roll_deg: Vec<f64>,
    joint_deg: Vec<f64>,
    ltr: Vec<[f64; 3]>,
    events: Vec<(String, f64)>,
}

impl DynamicResponse {
    /// `t_s` rising; per time the roll and world roll (degrees), the
    /// joint's angle (degrees) and the LTR of the rear axle, the front axle
    /// and the whole (each in [-1, 1]); events as (label, time s).
    pub fn new(
        title: impl Into<String>,
        t_s: Vec<f64>,
        roll_deg: Vec<f64>,
        world_roll_deg: Vec<f64>,
        joint_deg: Vec<f64>,
        ltr: Vec<[f64; 3]>,
        events: Vec<(String, f64)>,
    ) -> Result<Self, PlotError> {
        const WHAT: &str = "dynamic response";
        let n = t_s.len();
        if n < 2
            || [
                roll_deg.len(),
                world_roll_deg.len(),
                joint_deg.len(),
                ltr.len(),
            ]
            .iter()
            .any(|&k| k != n)
        {
            return Err(bad(
                WHAT,
                "needs at least two times, each with its roll, joint angle and LTR",
            ));
        }
        all_finite(WHAT, "time", t_s.iter().copied())?;
        all_finite(
            WHAT,
            "roll",
            roll_deg.iter().chain(&world_roll_deg).copied(),
        )?;
        all_finite(WHAT, "joint angle", joint_deg.iter().copied())?;
        all_finite(WHAT, "LTR", ltr.iter().flatten().copied())?;
        all_finite(WHAT, "event", events.iter().map(|e| e.1))?;
        if t_s.windows(2).any(|w| !(w[1] > w[0])) {
            return Err(bad(WHAT, "the times must rise"));
        }
        Ok(Self {
            title: title.into(),
            t_s,
            roll_deg,
            world_roll_deg,
            joint_deg,
            ltr,
            events,
        })
    }
}

/// A run's wheel loads against time.
#[derive(Clone, Debug, PartialEq)]
pub struct WheelLoadsTime {
    title: String,
    t_s: Vec<f64>,
    loads_n: Vec<[f64; 4]>,
    events: Vec<(String, f64)>,
}

impl WheelLoadsTime {
    /// `t_s` rising, with each wheel's load (N: rear left, rear right,
    /// front left, front right); events as (label, time s).
    pub fn new(
        title: impl Into<String>,
        t_s: Vec<f64>,
        loads_n: Vec<[f64; 4]>,
        events: Vec<(String, f64)>,
    ) -> Result<Self, PlotError> {
        const WHAT: &str = "wheel loads";
        if t_s.len() < 2 || t_s.len() != loads_n.len() {
            return Err(bad(WHAT, "needs at least two times, each with four loads"));
        }
        all_finite(WHAT, "time", t_s.iter().copied())?;
        all_finite(WHAT, "load", loads_n.iter().flatten().copied())?;
        all_finite(WHAT, "event", events.iter().map(|e| e.1))?;
        if t_s.windows(2).any(|w| !(w[1] > w[0])) {
            return Err(bad(WHAT, "the times must rise"));
        }
        Ok(Self {
            title: title.into(),
            t_s,
            loads_n,
            events,
        })
    }
}

/// Critical heights against slope, one curve per speed; a cell without an
/// overturn up to the search's limit is left out of its curve and marked
/// at the top.
#[derive(Clone, Debug, PartialEq)]
pub struct CriticalHeights {
    title: String,
    slopes_deg: Vec<f64>,
    series: Vec<(String, Vec<Option<f64>>)>,
}

impl CriticalHeights {
    /// `slopes_deg` rising; each series a label (a speed) and one height
    /// per slope (m; `None`: no overturn found).
    pub fn new(
        title: impl Into<String>,
        slopes_deg: Vec<f64>,
        series: Vec<(String, Vec<Option<f64>>)>,
    ) -> Result<Self, PlotError> {
        const WHAT: &str = "critical heights";
        if slopes_deg.is_empty() || series.is_empty() || series.len() > SERIES.len() {
            return Err(bad(WHAT, "needs at least one slope and from 1 to 8 series"));
        }
        all_finite(WHAT, "slope", slopes_deg.iter().copied())?;
        for (label, h) in &series {
            if h.len() != slopes_deg.len() {
                return Err(bad(
                    WHAT,
                    format!("series {label} needs one height per slope"),
                ));
            }
            all_finite(WHAT, "height", h.iter().flatten().copied())?;
        }
        if slopes_deg.windows(2).any(|w| !(w[1] > w[0])) {
            return Err(bad(WHAT, "the slopes must rise"));
        }
        Ok(Self {
            title: title.into(),
            slopes_deg,
            series,
        })
    }
}

type Chart<'a, DB> = ChartContext<'a, DB, Cartesian2d<RangedCoordf64, RangedCoordf64>>;

/// A line chart's axes with `decimals` on each axis's labels.
fn mesh<'a, DB: DrawingBackend + 'a>(
    chart: &mut Chart<'a, DB>,
    x_desc: &str,
    y_desc: &str,
    x_decimals: usize,
    y_decimals: usize,
) -> Result<(), PlotError> {
    chart
        .configure_mesh()
        .x_desc(x_desc)
        .y_desc(y_desc)
        .x_labels(10)
        .y_labels(6)
        .label_style((FONT, text::TICK))
        .axis_desc_style((FONT, text::LABEL))
        .x_label_formatter(&|v| format!("{v:.x_decimals$}"))
        .y_label_formatter(&|v| format!("{v:.y_decimals$}"))
        .light_line_style(WHITE.mix(0.0))
        .bold_line_style(BLACK.mix(0.12))
        .draw()
        .drawn()
}

/// A range around `values` with a margin, at least `min_span` wide.
fn span(values: impl Iterator<Item = f64>, min_span: f64) -> (f64, f64) {
    let (lo, hi) = values.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
        (a.min(v), b.max(v))
    });
    let mid = 0.5 * (lo + hi);
    let half = (0.5 * (hi - lo)).max(0.5 * min_span) * 1.08;
    (mid - half, mid + half)
}

fn events_on<DB: DrawingBackend>(
    chart: &mut Chart<'_, DB>,
    events: &[(String, f64)],
    y: (f64, f64),
) -> Result<(), PlotError> {
    for (_, at) in events {
        chart
            .draw_series(DashedLineSeries::new(
                vec![(*at, y.0), (*at, y.1)],
                6,
                4,
                BLACK.mix(0.6).stroke_width(2),
            ))
            .drawn()?;
    }
    Ok(())
}

fn event_entries(events: &[(String, f64)], entries: &mut Vec<(Symbol, String)>) {
    if !events.is_empty() {
        entries.push((Symbol::None, String::new()));
    }
    for (label, at) in events {
        entries.push((Symbol::Line(BLACK, 2), format!("{label} {at:.3} s")));
    }
}

impl Figure for DynamicResponse {
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), PlotError> {
        let root = crate::titled(root, &self.title)?;
        let (w, _) = root.dim_in_pixel();
        let (plots, key_area) = root.split_horizontally(w.saturating_sub(KEY_AREA_PX));
        let panels = plots.split_evenly((3, 1));
        let x = (self.t_s[0], self.t_s[self.t_s.len() - 1]);
        let t = &self.t_s;
        let mut entries = Vec::new();
        // Roll.
        let y = span(
            self.roll_deg.iter().chain(&self.world_roll_deg).copied(),
            2.0,
        );
        let mut c = ChartBuilder::on(&panels[0])
            .margin(10)
            .x_label_area_size(30)
            .y_label_area_size(75)
            .build_cartesian_2d(x.0..x.1, y.0..y.1)
            .drawn()?;
        mesh(&mut c, "", "roll (°)", 2, 1)?;
        for (k, (v, name)) in [
            (&self.roll_deg, "roll (ground)"),
            (&self.world_roll_deg, "roll (vertical)"),
        ]
        .into_iter()
        .enumerate()
        {
            c.draw_series(LineSeries::new(
                t.iter().copied().zip(v.iter().copied()),
                SERIES[k].stroke_width(2),
            ))
            .drawn()?;
            entries.push((Symbol::Line(SERIES[k], 2), name.to_string()));
        }
        events_on(&mut c, &self.events, y)?;
        // Joint.
        let y = span(self.joint_deg.iter().copied(), 2.0);
        let mut c = ChartBuilder::on(&panels[1])
            .margin(10)
            .x_label_area_size(30)
            .y_label_area_size(75)
            .build_cartesian_2d(x.0..x.1, y.0..y.1)
            .drawn()?;
        mesh(&mut c, "", "joint angle (°)", 2, 1)?;
        c.draw_series(LineSeries::new(
            t.iter().copied().zip(self.joint_deg.iter().copied()),
            SERIES[2].stroke_width(2),
        ))
        .drawn()?;
        entries.push((Symbol::Line(SERIES[2], 2), "joint angle".to_string()));
        events_on(&mut c, &self.events, y)?;
        // LTR.
        let y = (-1.05, 1.05);
        let mut c = ChartBuilder::on(&panels[2])
            .margin(10)
            .x_label_area_size(45)
            .y_label_area_size(75)
            .build_cartesian_2d(x.0..x.1, y.0..y.1)
            .drawn()?;
        mesh(&mut c, "time (s)", "LTR", 2, 1)?;
        for (k, name) in ["LTR rear", "LTR front", "LTR"].iter().enumerate() {
            c.draw_series(LineSeries::new(
                t.iter().copied().zip(self.ltr.iter().map(|l| l[k])),
                SERIES[3 + k].stroke_width(if k == 2 { 3 } else { 2 }),
            ))
            .drawn()?;
            entries.push((Symbol::Line(SERIES[3 + k], 2), (*name).to_string()));
        }
        events_on(&mut c, &self.events, y)?;
        event_entries(&self.events, &mut entries);
        key::column(&key_area, &entries, (0, 30))
    }
}

const WHEELS: [&str; 4] = ["rear left", "rear right", "front left", "front right"];

impl Figure for WheelLoadsTime {
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), PlotError> {
        let root = crate::titled(root, &self.title)?;
        let (w, _) = root.dim_in_pixel();
        let (plot, key_area) = root.split_horizontally(w.saturating_sub(KEY_AREA_PX));
        let x = (self.t_s[0], self.t_s[self.t_s.len() - 1]);
        let top = self.loads_n.iter().flatten().fold(0.0f64, |a, b| a.max(*b));
        let y = (0.0, (top * 1.08).max(1.0));
        let mut c = ChartBuilder::on(&plot)
            .margin(16)
            .x_label_area_size(55)
            .y_label_area_size(80)
            .build_cartesian_2d(x.0..x.1, y.0..y.1)
            .drawn()?;
        mesh(&mut c, "time (s)", "wheel load (N)", 2, 0)?;
        let mut entries = Vec::new();
        for (k, name) in WHEELS.iter().enumerate() {
            c.draw_series(LineSeries::new(
                self.t_s
                    .iter()
                    .copied()
                    .zip(self.loads_n.iter().map(|l| l[k])),
                SERIES[k].stroke_width(2),
            ))
            .drawn()?;
            entries.push((Symbol::Line(SERIES[k], 3), (*name).to_string()));
        }
        events_on(&mut c, &self.events, y)?;
        event_entries(&self.events, &mut entries);
        key::column(&key_area, &entries, (0, 30))
    }
}

impl Figure for CriticalHeights {
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), PlotError> {
        let root = crate::titled(root, &self.title)?;
        let (w, _) = root.dim_in_pixel();
        let (plot, key_area) = root.split_horizontally(w.saturating_sub(KEY_AREA_PX));
        let (x0, x1) = match self.slopes_deg.as_slice() {
            [one] => (one - 1.0, one + 1.0),
            s => (s[0], s[s.len() - 1]),
        };
        let top = self
            .series
            .iter()
            .flat_map(|s| s.1.iter().flatten())
            .fold(0.0f64, |a, b| a.max(*b));
        let y1 = (top * 1.12).max(0.01);
        let mut c = ChartBuilder::on(&plot)
            .margin(16)
            .x_label_area_size(55)
            .y_label_area_size(80)
            .build_cartesian_2d(x0..x1, 0.0..y1)
            .drawn()?;
        mesh(&mut c, "slope (°)", "critical height (m)", 0, 2)?;
        let mut entries = Vec::new();
        for (k, (label, heights)) in self.series.iter().enumerate() {
            let colour = SERIES[k];
            let points: Vec<(f64, f64)> = self
                .slopes_deg
                .iter()
                .zip(heights)
                .filter_map(|(s, h)| h.map(|h| (*s, h)))
                .collect();
            c.draw_series(LineSeries::new(
                points.iter().copied(),
                colour.stroke_width(3),
            ))
            .drawn()?;
            c.draw_series(points.iter().map(|p| Circle::new(*p, 5, colour.filled())))
                .drawn()?;
            // No overturn found: a hollow mark at the top.
            c.draw_series(
                self.slopes_deg
                    .iter()
                    .zip(heights)
                    .filter(|(_, h)| h.is_none())
                    .map(|(s, _)| Circle::new((*s, y1 * 0.97), 6, colour.stroke_width(2))),
            )
            .drawn()?;
            entries.push((Symbol::Line(colour, 3), label.clone()));
        }
        if self.series.iter().any(|s| s.1.iter().any(Option::is_none)) {
            entries.push((Symbol::None, String::new()));
            entries.push((Symbol::None, "o at the top: no overturn".to_string()));
        }
        key::column(&key_area, &entries, (0, 30))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{render_png, render_svg, Size};

    #[test]
    fn figures_draw_and_bad_data_is_refused() {
        let t: Vec<f64> = (0..200).map(|i| i as f64 * 0.01).collect();
        let roll: Vec<f64> = t.iter().map(|x| 5.0 * (3.0 * x).sin()).collect();
        let world: Vec<f64> = roll.iter().map(|r| r + 10.0).collect();
        let ltr: Vec<[f64; 3]> = roll
            .iter()
            .map(|r| [r / 10.0, r / 12.0, r / 11.0])
            .collect();
        let fig = DynamicResponse::new(
            "drop",
            t.clone(),
            roll.clone(),
            world,
            roll.clone(),
            ltr,
            vec![("first unload".into(), 0.5)],
        )
        .unwrap();
        assert!(render_svg(&fig, Size::WIDE).unwrap().contains("LTR"));
        assert!(render_png(&fig, Size::WIDE)
            .unwrap()
            .starts_with(b"\x89PNG"));
        let loads: Vec<[f64; 4]> = t
            .iter()
            .map(|x| [1000.0 + x, 900.0, 2000.0, 2100.0])
            .collect();
        let fig = WheelLoadsTime::new("loads", t.clone(), loads, Vec::new()).unwrap();
        assert!(render_svg(&fig, Size::WIDE).unwrap().contains("wheel load"));
        let fig = CriticalHeights::new(
            "critical",
            vec![0.0, 5.0, 10.0],
            vec![("2 m/s".into(), vec![Some(0.3), Some(0.2), None])],
        )
        .unwrap();
        assert!(render_svg(&fig, Size::WIDE)
            .unwrap()
            .contains("no overturn"));
        assert!(WheelLoadsTime::new("x", vec![0.0, 0.0], vec![[0.0; 4]; 2], Vec::new()).is_err());
        assert!(
            CriticalHeights::new("x", vec![0.0], vec![("a".into(), vec![Some(f64::NAN)])]).is_err()
        );
    }
}
