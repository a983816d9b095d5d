//! Time histories of a manoeuvre, after the paper's figures 6-8: bucket CG x and z and the
//! carry angle against time, one line per run (with and without the artificial loads).

use super::{colour, draw_mesh, err, extent, padded, text, Figure, PlotError, LABEL_PX};
use plotters::coord::Shift;
use plotters::prelude::*;

/// One run's time history (s, m, deg).
#[derive(Debug, Clone, PartialEq)]
pub struct History {
    pub label: String,
    pub time_s: Vec<f64>,
    pub bucket_cg_x_m: Vec<f64>,
    pub bucket_cg_z_m: Vec<f64>,
    pub carry_angle_deg: Vec<f64>,
}

/// What a history picture shows.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Quantity {
    BucketX,
    BucketZ,
    CarryAngle,
}

impl Quantity {
    pub const ALL: [Quantity; 3] = [Quantity::BucketX, Quantity::BucketZ, Quantity::CarryAngle];

    /// File name stem of its picture.
    pub fn stem(self) -> &'static str {
        match self {
            Quantity::BucketX => "maneuver-bucket-x",
            Quantity::BucketZ => "maneuver-bucket-z",
            Quantity::CarryAngle => "maneuver-carry-angle",
        }
    }

    fn axis(self) -> &'static str {
        match self {
            Quantity::BucketX => "bucket CG x, out along the boom (m)",
            Quantity::BucketZ => "bucket CG z, height above the ground (m)",
            Quantity::CarryAngle => "carry angle, lip up positive (deg)",
        }
    }

    /// Picture title.
    pub fn title(self) -> &'static str {
        match self {
            Quantity::BucketX => "Bucket CG x against time",
            Quantity::BucketZ => "Bucket CG z against time",
            Quantity::CarryAngle => "Bucket carry angle against time",
        }
    }

    fn values(self, h: &History) -> &[f64] {
        match self {
            Quantity::BucketX => &h.bucket_cg_x_m,
            Quantity::BucketZ => &h.bucket_cg_z_m,
            Quantity::CarryAngle => &h.carry_angle_deg,
        }
    }

    /// Where the legend goes: away from the line's path (x falls, z and the angle rise).
    fn legend_at(self) -> SeriesLabelPosition {
        match self {
            Quantity::BucketX => SeriesLabelPosition::UpperRight,
            Quantity::BucketZ | Quantity::CarryAngle => SeriesLabelPosition::LowerRight,
        }
    }

    /// Smallest span of the value axis (m or deg), so that a still line is not blown up.
    fn min_span(self) -> f64 {
        match self {
            Quantity::BucketX | Quantity::BucketZ => 0.01,
            Quantity::CarryAngle => 2.0,
        }
    }
}

/// One quantity of every run against time.
pub struct HistoryFigure<'a> {
    pub runs: &'a [History],
    pub quantity: Quantity,
    pub title: String,
}

/// Line styles of the runs: solid, then dashed (the paper's second case), then dotted.
fn dashed(i: usize) -> Option<(u32, u32)> {
    match i % 3 {
        0 => None,
        1 => Some((10, 6)),
        _ => Some((3, 4)),
    }
}

impl Figure for HistoryFigure<'_> {
    fn size(&self) -> (u32, u32) {
        (1100, 650)
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), PlotError> {
        let q = self.quantity;
        let (t0, t1) =
            extent(self.runs.iter().flat_map(|h| h.time_s.iter().copied())).unwrap_or((0.0, 1.0));
        let (y0, y1) = extent(self.runs.iter().flat_map(|h| q.values(h).iter().copied()))
            .unwrap_or((0.0, 1.0));
        let mut ch = ChartBuilder::on(root)
            .caption(&self.title, text(super::CAPTION_PX))
            .margin(15)
            .x_label_area_size(60)
            .y_label_area_size(90)
            .build_cartesian_2d(padded(t0, t1, 0.0, 1.0), padded(y0, y1, 0.08, q.min_span()))
            .map_err(err)?;
        draw_mesh(&mut ch, "time (s)", q.axis())?;
        for (i, h) in self.runs.iter().enumerate() {
            let col = colour(i);
            let pts: Vec<(f64, f64)> = h
                .time_s
                .iter()
                .copied()
                .zip(q.values(h).iter().copied())
                .filter(|(t, v)| t.is_finite() && v.is_finite())
                .collect();
            let style = col.stroke_width(2);
            let series = match dashed(i) {
                None => ch.draw_series(LineSeries::new(pts, style)).map_err(err)?,
                Some((dash, gap)) => ch
                    .draw_series(DashedLineSeries::new(pts, dash, gap, style))
                    .map_err(err)?,
            };
            series.label(h.label.clone()).legend(move |(x, y)| {
                PathElement::new(vec![(x, y), (x + 28, y)], col.stroke_width(3))
            });
        }
        ch.configure_series_labels()
            .position(q.legend_at())
            .background_style(WHITE.mix(0.9))
            .border_style(BLACK)
            .label_font(text(LABEL_PX))
            .draw()
            .map_err(err)
    }
}
