//! The pose chart's pictures, after the paper's figures 11-14: the bucket in the vertical boom
//! plane for every cycle, the carry angle against drag length, and every segment's largest
//! tension against drag length.

use super::{
    colour, draw_mesh, err, extent, padded, text, tick, Figure, PlotError, DESC_PX, LABEL_PX,
    NOTE_PX,
};
use crate::chart::{Chart, ChartPoint, Status};
use plotters::coord::types::RangedCoordf64;
use plotters::coord::Shift;
use plotters::prelude::*;

/// A measured pose drawn over a cycle (world, m; deg).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MeasuredMark {
    /// Index of the chart cycle (hoist length) it belongs to.
    pub cycle: usize,
    pub drag_m: f64,
    /// Bucket CG along the boom plane's horizontal (m) and height (m), if measured.
    pub cg_r_m: Option<f64>,
    pub cg_z_m: Option<f64>,
    pub carry_deg: Option<f64>,
}

/// Horizontal distance along the boom at `azimuth_rad` of a world point (m).
pub fn along_boom(p: [f64; 3], azimuth_rad: f64) -> f64 {
    p[0] * azimuth_rad.cos() + p[1] * azimuth_rad.sin()
}

/// Legend name of a cycle.
pub fn cycle_label(hoist_m: f64) -> String {
    format!("hoist {hoist_m:.3} m ({:.1} ft)", hoist_m / 0.3048)
}

/// Legend name of a cycle's predicted line ("predicted" only when measured points are drawn).
fn predicted(hoist_m: f64, measured: &[MeasuredMark]) -> String {
    if measured.is_empty() {
        cycle_label(hoist_m)
    } else {
        format!("{} (predicted)", cycle_label(hoist_m))
    }
}

fn converged(c: &[ChartPoint]) -> impl Iterator<Item = &ChartPoint> {
    c.iter().filter(|p| p.status == Status::Converged)
}

fn unreachable(c: &[ChartPoint]) -> impl Iterator<Item = &ChartPoint> {
    c.iter().filter(|p| p.status == Status::Unreachable)
}

/// Drag lengths annotated on the pose picture: every `ANNOTATE_EVERY`-th point and the last.
const ANNOTATE_EVERY: usize = 4;
/// Length of the tick drawn from the bucket CG towards its lip (m).
const LIP_TICK_M: f64 = 0.12;

/// Figure 11: bucket CG in the vertical boom plane, one line per hoist length.
pub struct PoseFigure<'a> {
    pub chart: &'a Chart,
    pub measured: &'a [MeasuredMark],
    pub title: String,
}

impl PoseFigure<'_> {
    /// Plot ranges with one metre the same length on both axes.
    fn ranges(&self, plot_px: (f64, f64)) -> (std::ops::Range<f64>, std::ops::Range<f64>) {
        let a = self.chart.azimuth_rad;
        let pts = self
            .chart
            .points()
            .map(|p| (along_boom(p.bucket_cg_m, a), p.bucket_cg_m[2]))
            .chain(
                self.chart
                    .machine
                    .iter()
                    .map(|m| (along_boom(m.position_m, a), m.position_m[2])),
            )
            .chain(
                self.measured
                    .iter()
                    .filter_map(|m| Some((m.cg_r_m?, m.cg_z_m?))),
            )
            .chain(std::iter::once((0.0, 0.0)));
        let pts: Vec<(f64, f64)> = pts.collect();
        let (x0, x1) = extent(pts.iter().map(|p| p.0)).unwrap_or((0.0, 1.0));
        let (z0, z1) = extent(pts.iter().map(|p| p.1)).unwrap_or((0.0, 1.0));
        let x = padded(x0, x1, 0.06, 1.0);
        let z = padded(z0, z1, 0.08, 1.0);
        // Widen the shorter side so that metres per pixel agree.
        let per_px = ((x.end - x.start) / plot_px.0).max((z.end - z.start) / plot_px.1);
        let grow = |r: std::ops::Range<f64>, px: f64| {
            let mid = 0.5 * (r.start + r.end);
            (mid - 0.5 * per_px * px)..(mid + 0.5 * per_px * px)
        };
        (grow(x, plot_px.0), grow(z, plot_px.1))
    }
}

/// Pixel margins of the pose picture: left label area, bottom label area, caption, margin.
const POSE_Y_AREA: u32 = 80;
const POSE_X_AREA: u32 = 60;
const POSE_TOP: u32 = 50;
const POSE_MARGIN: u32 = 15;

impl Figure for PoseFigure<'_> {
    fn size(&self) -> (u32, u32) {
        (1200, 820)
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), PlotError> {
        let (w, h) = self.size();
        let plot_px = (
            f64::from(w - POSE_Y_AREA - 2 * POSE_MARGIN),
            f64::from(h - POSE_X_AREA - POSE_TOP - 2 * POSE_MARGIN),
        );
        let (xr, zr) = self.ranges(plot_px);
        let a = self.chart.azimuth_rad;
        let mut ch = ChartBuilder::on(root)
            .caption(&self.title, text(super::CAPTION_PX))
            .margin(POSE_MARGIN)
            .x_label_area_size(POSE_X_AREA)
            .y_label_area_size(POSE_Y_AREA)
            .build_cartesian_2d(xr.clone(), zr.clone())
            .map_err(err)?;
        draw_mesh(
            &mut ch,
            "distance out along the boom from the swing axis (m)",
            "height above the ground (m)",
        )?;
        // The ground.
        ch.draw_series(LineSeries::new(
            vec![(xr.start, 0.0), (xr.end, 0.0)],
            RGBColor(140, 100, 60).stroke_width(2),
        ))
        .map_err(err)?;
        ch.draw_series(std::iter::once(Text::new(
            "ground",
            (xr.start + 0.02 * (xr.end - xr.start), 0.0),
            text(NOTE_PX),
        )))
        .map_err(err)?;
        for m in &self.chart.machine {
            let p = (along_boom(m.position_m, a), m.position_m[2]);
            let style = BLACK.filled();
            ch.draw_series(std::iter::once(TriangleMarker::new(p, 9, style)))
                .map_err(err)?;
            let label = format!("{} ({:.3}, {:.3}) m", m.name.replace('_', " "), p.0, p.1);
            let right_half = p.0 > 0.5 * (xr.start + xr.end);
            let dx = if right_half { -250 } else { -40 };
            ch.draw_series(std::iter::once(
                EmptyElement::at(p) + Text::new(label, (dx, 12), text(NOTE_PX)),
            ))
            .map_err(err)?;
        }
        for (i, c) in self.chart.cycles.iter().enumerate() {
            let col = colour(i);
            let pts: Vec<(f64, f64)> = converged(&c.points)
                .map(|p| (along_boom(p.bucket_cg_m, a), p.bucket_cg_m[2]))
                .collect();
            ch.draw_series(LineSeries::new(pts.clone(), col.stroke_width(2)))
                .map_err(err)?
                .label(predicted(c.hoist_m, self.measured))
                .legend(move |(x, y)| {
                    PathElement::new(vec![(x, y), (x + 24, y)], col.stroke_width(3))
                });
            ch.draw_series(pts.iter().map(|&p| Cross::new(p, 5, col.stroke_width(2))))
                .map_err(err)?;
            // The bucket's x axis (rear wall to lip) at every point.
            ch.draw_series(converged(&c.points).map(|p| {
                let r = along_boom(p.bucket_cg_m, a);
                let z = p.bucket_cg_m[2];
                let t = p.carry_angle_deg.to_radians();
                PathElement::new(
                    vec![(r, z), (r - LIP_TICK_M * t.cos(), z + LIP_TICK_M * t.sin())],
                    col.mix(0.6).stroke_width(1),
                )
            }))
            .map_err(err)?;
            let n = c.points.len();
            ch.draw_series(
                c.points
                    .iter()
                    .enumerate()
                    .filter(|(k, p)| {
                        p.status == Status::Converged && (k % ANNOTATE_EVERY == 0 || *k + 1 == n)
                    })
                    .map(|(_, p)| {
                        let q = (along_boom(p.bucket_cg_m, a), p.bucket_cg_m[2]);
                        EmptyElement::at(q)
                            + Text::new(format!("{:.2}", p.drag_m), (8, -18), text(NOTE_PX))
                    }),
            )
            .map_err(err)?;
            measured_marks(&mut ch, self.measured, i, c.hoist_m, col, |m| {
                Some((m.cg_r_m?, m.cg_z_m?))
            })?;
        }
        let refused: Vec<(f64, f64)> = self
            .chart
            .cycles
            .iter()
            .flat_map(|c| unreachable(&c.points))
            .map(|p| (along_boom(p.bucket_cg_m, a), p.bucket_cg_m[2]))
            .collect();
        if !refused.is_empty() {
            ch.draw_series(
                refused
                    .iter()
                    .map(|&p| Circle::new(p, 7, RGBColor(200, 0, 0).filled())),
            )
            .map_err(err)?
            .label("unreachable (refused: slack hoist or bucket on the ground)")
            .legend(|(x, y)| Circle::new((x + 12, y), 6, RGBColor(200, 0, 0).filled()));
        }
        tight_line_marks(&mut ch, self.chart)?;
        legend(&mut ch, SeriesLabelPosition::UpperLeft)?;
        ch.draw_series(std::iter::once(Text::new(
            "labels: drag rope length (m); ticks: bucket floor towards the lip",
            (
                xr.start + 0.45 * (xr.end - xr.start),
                zr.end - 0.03 * (zr.end - zr.start),
            ),
            text(NOTE_PX),
        )))
        .map_err(err)?;
        Ok(())
    }
}

/// Colour of the tight-line marks (orange) and of the rating marks (dark red).
const TIGHT: RGBColor = RGBColor(235, 140, 0);
const RATING: RGBColor = RGBColor(170, 0, 60);

/// On the pose picture: a ring around every tight-lined point, a dot on every point past a
/// rating, and the rating contour (each cycle's crossing, joined across the cycles).
fn tight_line_marks<'a, DB: DrawingBackend + 'a>(
    ch: &mut Ch<'a, DB>,
    chart: &Chart,
) -> Result<(), PlotError> {
    let a = chart.azimuth_rad;
    let at = |p: &ChartPoint| (along_boom(p.bucket_cg_m, a), p.bucket_cg_m[2]);
    let converged: Vec<&ChartPoint> = chart
        .points()
        .filter(|p| p.status == Status::Converged)
        .collect();
    let tight: Vec<(f64, f64)> = converged
        .iter()
        .filter(|p| p.tight_line)
        .map(|p| at(p))
        .collect();
    if !tight.is_empty() {
        ch.draw_series(
            tight
                .iter()
                .map(|&p| Circle::new(p, 10, TIGHT.stroke_width(2))),
        )
        .map_err(err)?
        .label("tight-lined (largest load at least the rig's tight-line factor times its weight)")
        .legend(|(x, y)| Circle::new((x + 12, y), 8, TIGHT.stroke_width(2)));
    }
    let over: Vec<(f64, f64)> = converged
        .iter()
        .filter(|p| p.highest_ratio >= 1.0)
        .map(|p| at(p))
        .collect();
    if !over.is_empty() {
        ch.draw_series(
            over.iter().map(|&p| {
                EmptyElement::at(p) + Rectangle::new([(-4, -4), (4, 4)], RATING.filled())
            }),
        )
        .map_err(err)?
        .label("past a segment's rated load")
        .legend(|(x, y)| Rectangle::new([(x + 8, y - 4), (x + 16, y + 4)], RATING.filled()));
    }
    let contour: Vec<(f64, f64)> = chart
        .cycles
        .iter()
        .flat_map(|c| c.rating_crossings.iter())
        .map(|x| (along_boom(x.bucket_cg_m, a), x.bucket_cg_m[2]))
        .filter(|p| p.0.is_finite() && p.1.is_finite())
        .collect();
    if !contour.is_empty() {
        ch.draw_series(LineSeries::new(contour.clone(), RATING.stroke_width(1)))
            .map_err(err)?;
        ch.draw_series(contour.iter().map(|&p| {
            EmptyElement::at(p) + Rectangle::new([(-6, -6), (6, 6)], RATING.stroke_width(2))
        }))
        .map_err(err)?
        .label("rated load reached (rating contour)")
        .legend(|(x, y)| Rectangle::new([(x + 6, y - 6), (x + 18, y + 6)], RATING.stroke_width(2)));
    }
    Ok(())
}

fn legend<'a, DB: DrawingBackend + 'a>(
    ch: &mut Ch<'a, DB>,
    at: SeriesLabelPosition,
) -> Result<(), PlotError> {
    ch.configure_series_labels()
        .position(at)
        .background_style(WHITE.mix(0.9))
        .border_style(BLACK)
        .label_font(text(LABEL_PX))
        .draw()
        .map_err(err)
}

/// Drag-length axis range of a chart (m).
fn drag_range(chart: &Chart) -> std::ops::Range<f64> {
    let (d0, d1) = extent(chart.points().map(|p| p.drag_m)).unwrap_or((0.0, 1.0));
    padded(d0, d1, 0.03, 0.1)
}

/// Figures 12-14: carry angle against drag length, one line per hoist length.
pub struct CarryFigure<'a> {
    pub chart: &'a Chart,
    pub measured: &'a [MeasuredMark],
    pub title: String,
}

impl Figure for CarryFigure<'_> {
    fn size(&self) -> (u32, u32) {
        (1100, 750)
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), PlotError> {
        let vals = converged_points(self.chart)
            .map(|p| p.carry_angle_deg)
            .chain(self.measured.iter().filter_map(|m| m.carry_deg));
        let (y0, y1) = extent(vals).unwrap_or((-90.0, 90.0));
        let mut ch = ChartBuilder::on(root)
            .caption(&self.title, text(super::CAPTION_PX))
            .margin(15)
            .x_label_area_size(60)
            .y_label_area_size(80)
            .build_cartesian_2d(drag_range(self.chart), padded(y0, y1, 0.08, 5.0))
            .map_err(err)?;
        draw_mesh(
            &mut ch,
            "drag rope length from the drum (m)",
            "carry angle, lip up positive (deg)",
        )?;
        for (i, c) in self.chart.cycles.iter().enumerate() {
            let col = colour(i);
            let runs = converged_runs(&c.points, |p| p.carry_angle_deg);
            line_with_crosses(&mut ch, &runs, col, predicted(c.hoist_m, self.measured))?;
            measured_marks(&mut ch, self.measured, i, c.hoist_m, col, |m| {
                Some((m.drag_m, m.carry_deg?))
            })?;
        }
        refused_drags(&mut ch, self.chart)?;
        legend(&mut ch, SeriesLabelPosition::UpperRight)
    }
}

fn converged_points(chart: &Chart) -> impl Iterator<Item = &ChartPoint> {
    chart.points().filter(|p| p.status == Status::Converged)
}

type Ch<'a, DB> = ChartContext<'a, DB, Cartesian2d<RangedCoordf64, RangedCoordf64>>;

/// Cycle `cycle`'s measured poses as circles at `at(mark)` (marks without it skipped), with
/// one legend entry `<cycle> (measured)` if there are any.
fn measured_marks<'a, DB: DrawingBackend + 'a>(
    ch: &mut Ch<'a, DB>,
    measured: &[MeasuredMark],
    cycle: usize,
    hoist_m: f64,
    col: RGBColor,
    at: impl Fn(&MeasuredMark) -> Option<(f64, f64)>,
) -> Result<(), PlotError> {
    let marks: Vec<(f64, f64)> = measured
        .iter()
        .filter(|m| m.cycle == cycle)
        .filter_map(at)
        .collect();
    if !marks.is_empty() {
        ch.draw_series(
            marks
                .iter()
                .map(|&p| Circle::new(p, 6, col.stroke_width(2))),
        )
        .map_err(err)?
        .label(format!("{} (measured)", cycle_label(hoist_m)))
        .legend(move |(x, y)| Circle::new((x + 12, y), 6, col.stroke_width(2)));
    }
    Ok(())
}

/// A cycle's converged points as `(drag, y(point))`, split into runs of neighbours: a point
/// with no equilibrium (refused, not converged) breaks the line and gets no value.
pub fn converged_runs(
    points: &[ChartPoint],
    y: impl Fn(&ChartPoint) -> f64,
) -> Vec<Vec<(f64, f64)>> {
    let mut runs: Vec<Vec<(f64, f64)>> = Vec::new();
    let mut open = false;
    for p in points {
        if p.status != Status::Converged {
            open = false;
        } else if open {
            if let Some(r) = runs.last_mut() {
                r.push((p.drag_m, y(p)));
            }
        } else {
            runs.push(vec![(p.drag_m, y(p))]);
            open = true;
        }
    }
    runs
}

/// A line with a cross at every point, for each run; one legend entry.
fn line_with_crosses<'a, DB, X, Y>(
    ch: &mut ChartContext<'a, DB, Cartesian2d<X, Y>>,
    runs: &[Vec<(f64, f64)>],
    col: RGBColor,
    label: String,
) -> Result<(), PlotError>
where
    DB: DrawingBackend + 'a,
    X: Ranged<ValueType = f64>,
    Y: Ranged<ValueType = f64>,
{
    for (k, pts) in runs.iter().enumerate() {
        let line = ch
            .draw_series(LineSeries::new(pts.to_vec(), col.stroke_width(2)))
            .map_err(err)?;
        if k == 0 {
            line.label(label.clone()).legend(move |(x, y)| {
                PathElement::new(vec![(x, y), (x + 24, y)], col.stroke_width(3))
            });
        }
        ch.draw_series(pts.iter().map(|&p| Cross::new(p, 5, col.stroke_width(2))))
            .map_err(err)?;
    }
    Ok(())
}

/// Every refused point as a dashed vertical line at its drag length, in its cycle's colour:
/// there is no equilibrium, so no value to draw.
fn refused_drags<'a, DB: DrawingBackend + 'a>(
    ch: &mut Ch<'a, DB>,
    chart: &Chart,
) -> Result<(), PlotError> {
    let y = ch.y_range();
    let mut first = true;
    for (i, c) in chart.cycles.iter().enumerate() {
        let col = colour(i);
        for p in c.points.iter().filter(|p| p.status == Status::Unreachable) {
            let line = ch
                .draw_series(DashedLineSeries::new(
                    vec![(p.drag_m, y.start), (p.drag_m, y.end)],
                    8,
                    6,
                    col.stroke_width(2),
                ))
                .map_err(err)?;
            if std::mem::take(&mut first) {
                line.label("dashed: a refused point's drag length (no equilibrium, no value)")
                    .legend(|(x, y)| {
                        PathElement::new(vec![(x, y), (x + 24, y)], BLACK.stroke_width(1))
                    });
            }
        }
    }
    Ok(())
}

/// Smallest tension the log-scale tension panels show (N).
const TENSION_FLOOR_N: f64 = 0.01;

/// A log axis over data from `lo` to `hi` (> 0): its range and tick values, 1-2-5 in every
/// decade, or only the powers of ten (and their threes) when that is too many, or 1 to 9 when
/// too few. Both ends of the range are ticks, so every value lies between two labels.
pub fn log_axis(lo: f64, hi: f64) -> (std::ops::Range<f64>, Vec<f64>) {
    let hi = hi.max(lo);
    let covering = |ms: &[f64]| -> Vec<f64> {
        let (e0, e1) = (lo.log10().floor() as i32 - 1, hi.log10().ceil() as i32 + 1);
        let all: Vec<f64> = (e0..=e1)
            .flat_map(|e| ms.iter().map(move |m| m * 10f64.powi(e)))
            .collect();
        // The ticks next below `lo` and next above `hi` (a value on a tick is its own end).
        let first = all
            .iter()
            .rposition(|v| *v <= lo * (1.0 + 1e-9))
            .unwrap_or(0);
        let last = all
            .iter()
            .position(|v| *v >= hi * (1.0 - 1e-9))
            .unwrap_or(all.len() - 1)
            .max(first + 1);
        all[first..=last].to_vec()
    };
    let t = covering(&[1.0, 2.0, 5.0]);
    let t = if t.len() > 8 {
        let t3 = covering(&[1.0, 3.0]);
        if t3.len() > 8 {
            covering(&[1.0])
        } else {
            t3
        }
    } else if t.len() < 3 {
        covering(&[1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0, 9.0])
    } else {
        t
    };
    (t[0]..t[t.len() - 1], t)
}

/// One tension panel's data: segment `k`'s largest tension (N) per cycle as runs of converged
/// points ([`converged_runs`]; a value below the panel's floor is drawn at the floor), the log
/// axis range that holds them all and its ticks.
#[derive(Debug, Clone, PartialEq)]
pub struct TensionPanel {
    pub runs: Vec<Vec<Vec<(f64, f64)>>>,
    pub range: std::ops::Range<f64>,
    pub ticks: Vec<f64>,
}

impl TensionPanel {
    pub fn of(chart: &Chart, k: usize) -> TensionPanel {
        let tmax = |p: &ChartPoint| p.segments.get(k).map_or(f64::NAN, |s| s.tension_max_n);
        let (y0, y1) = extent(converged_points(chart).map(tmax)).unwrap_or((1.0, 10.0));
        // Log scale: a tight line pulls a hundred times the rig weight, a hanging chain a
        // fraction of a newton; tensions below the floor are drawn at the floor.
        let floor = y0.max(y1 * 1e-4).max(TENSION_FLOOR_N);
        let (range, ticks) = log_axis(floor, y1);
        let runs = chart
            .cycles
            .iter()
            .map(|c| converged_runs(&c.points, |p| tmax(p).max(floor)))
            .collect();
        TensionPanel { runs, range, ticks }
    }
}

/// The largest element tension of every segment against drag length, a panel per segment.
pub struct TensionFigure<'a> {
    pub chart: &'a Chart,
    pub title: String,
}

impl TensionFigure<'_> {
    fn grid(&self) -> (usize, usize) {
        let n = self.chart.segment_names.len().max(1);
        let cols = (n as f64).sqrt().ceil() as usize;
        (n.div_ceil(cols), cols)
    }
}

impl Figure for TensionFigure<'_> {
    fn size(&self) -> (u32, u32) {
        let (rows, cols) = self.grid();
        (560 * cols as u32, 80 + 400 * rows as u32)
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), PlotError> {
        let root = root
            .titled(&self.title, text(super::CAPTION_PX))
            .map_err(err)?;
        let (rows, cols) = self.grid();
        let panels = root.split_evenly((rows, cols));
        for (k, (name, area)) in self.chart.segment_names.iter().zip(&panels).enumerate() {
            let panel = TensionPanel::of(self.chart, k);
            let mut ch = ChartBuilder::on(area)
                .caption(name.replace('_', " "), text(DESC_PX))
                .margin(12)
                .x_label_area_size(50)
                .y_label_area_size(70)
                .build_cartesian_2d(
                    drag_range(self.chart),
                    panel
                        .range
                        .clone()
                        .log_scale()
                        .with_key_points(panel.ticks.clone()),
                )
                .map_err(err)?;
            ch.configure_mesh()
                .x_desc("drag rope length (m)")
                .y_desc("largest tension (N)")
                .axis_desc_style(text(NOTE_PX + 1))
                .label_style(text(NOTE_PX))
                .x_labels(6)
                .y_label_formatter(&|v| tick(*v))
                .x_label_formatter(&|v| tick(*v))
                .light_line_style(RGBColor(235, 235, 235))
                .draw()
                .map_err(err)?;
            for (i, (c, runs)) in self.chart.cycles.iter().zip(&panel.runs).enumerate() {
                line_with_crosses(&mut ch, runs, colour(i), cycle_label(c.hoist_m))?;
            }
            if k == 0 {
                ch.configure_series_labels()
                    .position(SeriesLabelPosition::UpperRight)
                    .background_style(WHITE.mix(0.9))
                    .border_style(BLACK)
                    .label_font(text(NOTE_PX))
                    .draw()
                    .map_err(err)?;
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn log_axis_ends_on_ticks_around_the_data() {
        // Spans of one to six decades, on and off the ticks, and a single value.
        for (lo, hi) in [
            (15.0, 1.0e6),
            (3.1, 4.0),
            (0.012, 950.0),
            (11.0, 30000.0),
            (0.5, 0.5),
            (10.0, 10.0),
            (120.0, 180.0),
        ] {
            let (range, ticks) = log_axis(lo, hi);
            assert!(ticks.len() >= 2, "{lo}..{hi}: {ticks:?}");
            assert_eq!(range.start, ticks[0], "{lo}..{hi}");
            assert_eq!(range.end, ticks[ticks.len() - 1], "{lo}..{hi}");
            assert!(
                range.start <= lo && range.end >= hi,
                "{lo}..{hi}: {range:?}"
            );
            assert!(range.start < range.end, "{lo}..{hi}: {range:?}");
            assert!(ticks.windows(2).all(|w| w[0] < w[1]), "{ticks:?}");
            assert!(ticks.len() <= 9, "{lo}..{hi}: {ticks:?}");
        }
        // Six decades: only the powers of ten, from the one below the data.
        assert_eq!(log_axis(15.0, 1.0e6).1.first(), Some(&10.0));
    }
}
