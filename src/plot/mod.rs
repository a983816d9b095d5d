//! Pictures of charts and time histories, as SVG and PNG (plotters). Text is drawn with the
//! embedded DejaVu Sans (`DejaVuSans.ttf`, licence in `DejaVuSans-LICENSE.txt`), so no system
//! font is needed.

pub mod chart;
pub mod maneuver;

use plotters::coord::types::RangedCoordf64;
use plotters::coord::Shift;
use plotters::prelude::*;
use std::path::{Path, PathBuf};
use std::sync::OnceLock;

/// The embedded font's bytes.
static FONT: &[u8] = include_bytes!("DejaVuSans.ttf");

/// Font family every picture's text uses (the embedded DejaVu Sans is registered under it).
pub const FAMILY: &str = "sans-serif";

/// Text sizes (px): captions, axis descriptions, tick labels, annotations.
pub const CAPTION_PX: u32 = 30;
pub const DESC_PX: u32 = 22;
pub const LABEL_PX: u32 = 18;
pub const NOTE_PX: u32 = 15;

/// Line colours of the series, in order (a colour-blind-safe qualitative palette).
pub const PALETTE: [RGBColor; 8] = [
    RGBColor(0, 114, 178),
    RGBColor(213, 94, 0),
    RGBColor(0, 158, 115),
    RGBColor(204, 121, 167),
    RGBColor(86, 180, 233),
    RGBColor(230, 159, 0),
    RGBColor(120, 120, 120),
    RGBColor(0, 0, 0),
];

/// The colour of series `i`.
pub fn colour(i: usize) -> RGBColor {
    PALETTE[i % PALETTE.len()]
}

/// Why a picture could not be drawn or written.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{0}")]
pub struct PlotError(pub String);

/// Turn any drawing error into a `PlotError`.
pub fn err<E: std::fmt::Display>(e: E) -> PlotError {
    PlotError(e.to_string())
}

/// Register the embedded font once (plotters' ab_glyph text needs it before any text).
fn register_font() -> Result<(), PlotError> {
    static DONE: OnceLock<bool> = OnceLock::new();
    let ok = *DONE
        .get_or_init(|| plotters::style::register_font(FAMILY, FontStyle::Normal, FONT).is_ok());
    if ok {
        Ok(())
    } else {
        Err(PlotError(
            "the embedded DejaVu Sans font did not load".into(),
        ))
    }
}

/// A picture that can be drawn on any plotters backend.
pub trait Figure {
    /// Picture size (px).
    fn size(&self) -> (u32, u32);
    /// Draw on `root` (already filled white).
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), PlotError>;
}

/// Draw `fig` into `<stem>.svg` and `<stem>.png`; returns both paths.
pub fn save(fig: &impl Figure, stem: &Path) -> Result<Vec<PathBuf>, PlotError> {
    register_font()?;
    let svg = stem.with_extension("svg");
    let png = stem.with_extension("png");
    let (w, h) = fig.size();
    {
        let root = SVGBackend::new(&svg, (w, h)).into_drawing_area();
        root.fill(&WHITE).map_err(err)?;
        fig.draw(&root)?;
        root.present()
            .map_err(|e| PlotError(format!("writing {}: {e}", svg.display())))?;
    }
    {
        let root = BitMapBackend::new(&png, (w, h)).into_drawing_area();
        root.fill(&WHITE).map_err(err)?;
        fig.draw(&root)?;
        root.present()
            .map_err(|e| PlotError(format!("writing {}: {e}", png.display())))?;
    }
    Ok(vec![svg, png])
}

/// `lo..hi` widened by `pad` of its span on both sides (and by `min_span` if it is flat).
pub fn padded(lo: f64, hi: f64, pad: f64, min_span: f64) -> std::ops::Range<f64> {
    let (lo, hi) = if hi - lo < min_span {
        let mid = 0.5 * (lo + hi);
        (mid - 0.5 * min_span, mid + 0.5 * min_span)
    } else {
        (lo, hi)
    };
    let d = (hi - lo) * pad;
    (lo - d)..(hi + d)
}

/// Smallest and largest of `v` (`None` when empty or all non-finite).
pub fn extent(v: impl IntoIterator<Item = f64>) -> Option<(f64, f64)> {
    v.into_iter()
        .filter(|x| x.is_finite())
        .fold(None, |acc, x| match acc {
            None => Some((x, x)),
            Some((lo, hi)) => Some((lo.min(x), hi.max(x))),
        })
}

/// A linear chart's grid, tick labels ([`tick`]) and axis titles, in the figures' text sizes.
pub fn draw_mesh<DB: DrawingBackend>(
    ch: &mut ChartContext<'_, DB, Cartesian2d<RangedCoordf64, RangedCoordf64>>,
    x_desc: &str,
    y_desc: &str,
) -> Result<(), PlotError> {
    ch.configure_mesh()
        .x_desc(x_desc)
        .y_desc(y_desc)
        .x_label_formatter(&|v| tick(*v))
        .y_label_formatter(&|v| tick(*v))
        .axis_desc_style(text(DESC_PX))
        .label_style(text(LABEL_PX))
        .light_line_style(RGBColor(235, 235, 235))
        .draw()
        .map_err(err)
}

/// A text style in the embedded font.
pub fn text(px: u32) -> TextStyle<'static> {
    (FAMILY, px).into_font().color(&BLACK)
}

/// A tick label: at most four significant digits, no trailing zeros.
pub fn tick(v: f64) -> String {
    let a = v.abs();
    let decimals = if a == 0.0 || a >= 1000.0 {
        0
    } else {
        (3 - a.log10().floor() as i32).clamp(0, 6) as usize
    };
    let t = format!("{v:.decimals$}");
    let t = if t.contains('.') {
        t.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        t
    };
    if t == "-0" {
        "0".into()
    } else {
        t
    }
}
