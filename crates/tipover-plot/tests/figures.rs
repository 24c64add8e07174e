//! Every figure drawn from the publication's two tractors: the PNG decodes to
//! the size asked for, the SVG parses and holds the polygons and curves the
//! data call for, and bad data is refused with a message.
//!
//! The figures are also written to Cargo's scratch folder for this test
//! binary (`CARGO_TARGET_TMPDIR`), so that a person can look at them.

use std::f64::consts::PI;

use tipover::scenarios::circle::CircleSetup;
use tipover::support::overturn::{map_minima, static_overturn};
use tipover::vehicle::Vehicle;
use tipover_plot::{
    contour_lines, render_png, render_svg, CircleGrid, Heatmap, MapSeries, PhiCurves, PlotError,
    PublishedPoint, Size, StabilityMap, TopView, TopViewPosition, CONTOUR_LEVELS,
};

fn vehicle(text: &str) -> Vehicle {
    tipover::file::parse_vehicle(text).unwrap().vehicle
}

fn articulated() -> Vehicle {
    vehicle(include_str!(
        "../../../vehicles/mazzetto2013-articulated.toml"
    ))
}

fn conventional() -> Vehicle {
    vehicle(include_str!(
        "../../../vehicles/mazzetto2013-conventional.toml"
    ))
}

fn deg(x: f64) -> f64 {
    x * PI / 180.0
}

fn grid(v: &Vehicle, slopes_deg: &[f64], phi_step_deg: f64) -> CircleGrid {
    let setup = CircleSetup::new(v, 5.0).unwrap();
    let n = (360.0 / phi_step_deg).round() as usize;
    let phis: Vec<f64> = (0..=n).map(|i| deg(i as f64 * phi_step_deg)).collect();
    let slopes: Vec<f64> = slopes_deg.iter().map(|s| deg(*s)).collect();
    let si = slopes
        .iter()
        .map(|&s| {
            phis.iter()
                .map(|&p| setup.evaluate(s, p).unwrap().si_roll)
                .collect()
        })
        .collect();
    CircleGrid::new(phis, slopes, si).unwrap()
}

/// Write a figure for a person to look at; return the SVG's parsed counts.
fn both(name: &str, fig: &impl tipover_plot::Figure, size: Size) -> Counts {
    let png = render_png(fig, size).unwrap();
    let (w, h) = png_size(&png);
    assert_eq!((w, h), (size.width_px, size.height_px), "{name}.png size");
    let svg = render_svg(fig, size).unwrap();
    let dir = std::path::Path::new(env!("CARGO_TARGET_TMPDIR"));
    std::fs::write(dir.join(format!("{name}.png")), &png).unwrap();
    std::fs::write(dir.join(format!("{name}.svg")), &svg).unwrap();
    counts(&svg)
}

fn png_size(bytes: &[u8]) -> (u32, u32) {
    let decoder = png::Decoder::new(std::io::Cursor::new(bytes));
    let mut reader = decoder.read_info().unwrap();
    let mut buf = vec![0; reader.output_buffer_size().unwrap()];
    let info = reader.next_frame(&mut buf).unwrap();
    // Not blank: a figure has dark pixels (text, lines) and white ones.
    let dark = buf.chunks(3).filter(|p| p.iter().all(|c| *c < 80)).count();
    assert!(dark > 1000, "only {dark} dark pixels");
    (info.width, info.height)
}

#[derive(Debug, Default)]
struct Counts {
    polygons: usize,
    polylines: usize,
    /// Polylines of more than two points: data, not ticks or axes.
    curves: usize,
    rects: usize,
    texts: Vec<String>,
}

fn counts(svg: &str) -> Counts {
    let doc = roxmltree::Document::parse(svg).unwrap();
    let mut c = Counts::default();
    for n in doc.descendants() {
        match n.tag_name().name() {
            "polygon" => c.polygons += 1,
            "polyline" => {
                c.polylines += 1;
                let points = n
                    .attribute("points")
                    .unwrap_or("")
                    .split_whitespace()
                    .count();
                if points > 2 {
                    c.curves += 1;
                }
            }
            "rect" => c.rects += 1,
            "text" => c.texts.push(n.text().unwrap_or("").to_string()),
            _ => {}
        }
    }
    c
}

#[test]
fn top_view_has_one_polygon_per_position() {
    let v = articulated();
    let setup = CircleSetup::new(&v, 5.0).unwrap();
    let slope = deg(20.0);
    let positions: Vec<TopViewPosition> = (0..12)
        .map(|k| {
            let phi = deg(30.0 * f64::from(k));
            let s = setup.evaluate(slope, phi).unwrap();
            TopViewPosition::new(&setup.stance_at(phi).unwrap(), s.projected_cg_m, s.si_roll)
                .unwrap()
        })
        .collect();
    let fig = TopView::new("articulated, r = 5 m, α = 20°", slope, 5.0, positions).unwrap();
    let c = both("top-view", &fig, Size::SQUARE);
    assert_eq!(c.polygons, 12);
    assert!(c.texts.iter().any(|t| t.contains("X (m)")));
    assert!(c.texts.iter().any(|t| t.contains("downhill")));
}

#[test]
fn heatmap_has_the_contour_lines_of_its_data() {
    let slopes: Vec<f64> = (0..=40).map(f64::from).collect();
    let g = grid(&conventional(), &slopes, 5.0);
    let phis: Vec<f64> = g.phis_rad().iter().map(|p| p.to_degrees()).collect();
    let expected: usize = CONTOUR_LEVELS
        .iter()
        .map(|l| contour_lines(&phis, &slopes, g.si_roll(), *l).len())
        .sum();
    assert!(
        expected >= 4,
        "the conventional tractor crosses every level"
    );
    let fig = Heatmap::new("conventional", g).unwrap();
    let c = both("heatmap", &fig, Size::WIDE);
    assert_eq!(c.curves, expected);
    assert!(c.texts.iter().any(|t| t.contains("slope α (°)")));
    assert!(c.texts.iter().any(|t| t.contains("SI_roll")));
}

#[test]
fn curves_have_one_line_per_slope_and_the_published_points() {
    let slopes = [0.0, 10.0, 20.0, 30.0, 40.0];
    let g = grid(&articulated(), &slopes, 2.0);
    let published: Vec<PublishedPoint> = [89.0, 74.0, 57.0, 36.0]
        .iter()
        .zip([10.0, 20.0, 30.0, 40.0])
        .map(|(si, s)| PublishedPoint {
            phi_rad: deg(90.0),
            slope_rad: deg(s),
            si_roll: *si,
        })
        .collect();
    let fig = PhiCurves::new("articulated", g, published).unwrap();
    let c = both("curves", &fig, Size::WIDE);
    // One curve per slope (legend samples and the 0 % line have two points).
    assert_eq!(c.curves, slopes.len());
    // Two triangles per published point (fill and outline), two in the legend.
    assert_eq!(c.polygons, 2 * 4 + 2);
    assert!(c.texts.iter().any(|t| t.contains("published")));
    assert!(c.texts.iter().any(|t| t.contains("α = 40°")));
}

#[test]
fn stability_map_draws_each_vehicle_and_its_minima() {
    let series: Vec<MapSeries> = [
        ("articulated", articulated()),
        ("conventional", conventional()),
    ]
    .into_iter()
    .map(|(name, v)| {
        let stance = v.stance_straight();
        let headings: Vec<f64> = (0..72).map(|k| deg(5.0 * f64::from(k))).collect();
        let angles = headings
            .iter()
            .map(|h| static_overturn(&stance, *h).unwrap().angle_rad)
            .collect();
        MapSeries::new(name, headings, angles, map_minima(&stance).unwrap()).unwrap()
    })
    .collect();
    let fig = StabilityMap::new("two tractors", series).unwrap();
    let c = both("stability-map", &fig, Size::MAP);
    // Per vehicle one filled area.
    assert_eq!(c.polygons, 2);
    assert_eq!(
        c.texts.iter().filter(|t| t.contains("lateral min")).count(),
        2
    );
    assert!(c.texts.iter().any(|t| t.contains("nose uphill")));
}

#[test]
fn bad_data_is_refused_with_a_reason() {
    let err =
        CircleGrid::new(vec![0.0, 1.0], vec![0.0], vec![vec![1.0, f64::INFINITY]]).unwrap_err();
    assert!(err.to_string().contains("not a finite number"), "{err}");
    // NaN is a point with no index (the vehicle tips over there): drawn.
    let tips = CircleGrid::new(
        vec![0.0, 1.0, 2.0],
        vec![0.0, 0.5],
        vec![vec![90.0, 50.0, 40.0], vec![20.0, f64::NAN, 5.0]],
    )
    .unwrap();
    let heat = Heatmap::new("x", tips.clone()).unwrap();
    let curves = PhiCurves::new("x", tips, Vec::new()).unwrap();
    for svg in [
        render_svg(&heat, Size::WIDE),
        render_svg(&curves, Size::WIDE),
    ] {
        let svg = svg.unwrap();
        assert!(
            !svg.to_lowercase().contains("nan"),
            "no NaN coordinate in the drawing"
        );
    }
    let err = CircleGrid::new(vec![1.0, 0.0], vec![0.0], vec![vec![1.0, 2.0]]).unwrap_err();
    assert!(err.to_string().contains("ascend"), "{err}");
    let err = CircleGrid::new(vec![0.0, 1.0], vec![0.0], vec![vec![1.0]]).unwrap_err();
    assert!(err.to_string().contains("expected 1 rows"), "{err}");
    let one_slope = CircleGrid::new(vec![0.0, 1.0], vec![0.0], vec![vec![1.0, 2.0]]).unwrap();
    assert!(Heatmap::new("x", one_slope.clone()).is_err());
    let fig = PhiCurves::new("x", one_slope, Vec::new()).unwrap();
    let tiny = Size {
        width_px: 10,
        height_px: 10,
    };
    assert!(matches!(
        render_png(&fig, tiny),
        Err(PlotError::BadSize { .. })
    ));
    assert!(TopView::new("x", deg(95.0), 5.0, Vec::new()).is_err());
}
