//! A chart as a table: one row per point, cycle by cycle in sweep order, one named column per
//! quantity (SI). The CSV that `dragline chart` writes and the columns the Python package
//! returns are both this table, so they cannot disagree.
//!
//! Columns: `hoist_m`, `drag_m`, `azimuth_rad`, `status` (`converged`, `unreachable`,
//! `not_converged`), `bucket_cg_x_m`, `bucket_cg_y_m`, `bucket_cg_z_m`, `bucket_ref_x_m`,
//! `bucket_ref_y_m`, `bucket_ref_z_m`, `carry_angle_deg`, `pitch_deg`, `roll_deg`, `yaw_deg`,
//! then for every segment `<name>_` `tension_start_n`, `tension_end_n`, `tension_max_n`,
//! `slack` (0/1), `sagging` (0/1), then `force_residual` (of the rig weight) and `message`
//! (why a point is marked; empty when converged).

use super::point::ChartPoint;
use super::sweep::Chart;
use crate::measured::columns;

/// The cells of one column, one per point.
#[derive(Debug, Clone, PartialEq)]
pub enum Cells {
    /// A quantity in the unit its name ends with.
    Number(Vec<f64>),
    /// A yes/no flag (written 0/1).
    Flag(Vec<bool>),
    /// Text (the status and the message).
    Text(Vec<String>),
}

/// One named column.
#[derive(Debug, Clone, PartialEq)]
pub struct Column {
    pub name: String,
    pub cells: Cells,
}

impl Column {
    fn number(name: &str, points: &[&ChartPoint], f: impl Fn(&ChartPoint) -> f64) -> Column {
        Column {
            name: name.to_string(),
            cells: Cells::Number(points.iter().map(|p| f(p)).collect()),
        }
    }

    fn flag(name: String, points: &[&ChartPoint], f: impl Fn(&ChartPoint) -> bool) -> Column {
        Column {
            name,
            cells: Cells::Flag(points.iter().map(|p| f(p)).collect()),
        }
    }

    fn text(name: &str, points: &[&ChartPoint], f: impl Fn(&ChartPoint) -> String) -> Column {
        Column {
            name: name.to_string(),
            cells: Cells::Text(points.iter().map(|p| f(p)).collect()),
        }
    }

    /// Row `i` as CSV text: numbers as Rust prints them (the shortest text that reads back to
    /// the same `f64`), flags as 0/1, text quoted when it needs to be (RFC 4180).
    fn csv_cell(&self, i: usize) -> String {
        match &self.cells {
            Cells::Number(v) => v[i].to_string(),
            Cells::Flag(v) => u8::from(v[i]).to_string(),
            Cells::Text(v) => quote(&v[i]),
        }
    }
}

/// The table of a chart, columns in the order of the module's list.
pub fn columns(chart: &Chart) -> Vec<Column> {
    let points: Vec<&ChartPoint> = chart.points().collect();
    let p = &points;
    let mut out = vec![
        Column::number(columns::HOIST, p, |q| q.hoist_m),
        Column::number(columns::DRAG, p, |q| q.drag_m),
        Column::number(columns::AZIMUTH, p, |q| q.azimuth_rad),
        Column::text("status", p, |q| q.status.as_str().to_string()),
        Column::number(columns::CG_X, p, |q| q.bucket_cg_m[0]),
        Column::number(columns::CG_Y, p, |q| q.bucket_cg_m[1]),
        Column::number(columns::CG_Z, p, |q| q.bucket_cg_m[2]),
        Column::number("bucket_ref_x_m", p, |q| q.bucket_reference_m[0]),
        Column::number("bucket_ref_y_m", p, |q| q.bucket_reference_m[1]),
        Column::number("bucket_ref_z_m", p, |q| q.bucket_reference_m[2]),
        Column::number(columns::CARRY, p, |q| q.carry_angle_deg),
        Column::number("pitch_deg", p, |q| q.pitch_deg),
        Column::number("roll_deg", p, |q| q.roll_deg),
        Column::number("yaw_deg", p, |q| q.yaw_deg),
    ];
    for (k, s) in chart.segment_names.iter().enumerate() {
        out.push(Column::number(&format!("{s}_tension_start_n"), p, |q| {
            q.segments[k].tension_start_n
        }));
        out.push(Column::number(&format!("{s}_tension_end_n"), p, |q| {
            q.segments[k].tension_end_n
        }));
        out.push(Column::number(&format!("{s}_tension_max_n"), p, |q| {
            q.segments[k].tension_max_n
        }));
        out.push(Column::flag(format!("{s}_slack"), p, |q| {
            q.segments[k].slack
        }));
        out.push(Column::flag(format!("{s}_sagging"), p, |q| {
            q.segments[k].sagging
        }));
        out.push(Column::number(&format!("{s}_load_ratio"), p, |q| {
            q.segments[k].load_ratio
        }));
    }
    out.push(Column::number("load_factor", p, |q| q.load_factor));
    out.push(Column::flag("tight_line".into(), p, |q| q.tight_line));
    out.push(Column::number("highest_ratio", p, |q| q.highest_ratio));
    out.push(Column::text("highest_ratio_segment", p, |q| {
        q.highest_ratio_segment.clone().unwrap_or_default()
    }));
    out.push(Column::number("largest_rate_hoist_n_per_m", p, |q| {
        q.largest_rate_hoist_n_per_m
    }));
    out.push(Column::number("largest_rate_drag_n_per_m", p, |q| {
        q.largest_rate_drag_n_per_m
    }));
    out.push(Column::number("force_residual", p, |q| q.force_residual));
    out.push(Column::text("message", p, |q| {
        q.message.clone().unwrap_or_default()
    }));
    out
}

/// The CSV text of a chart: a header row of the column names, then one row per point.
pub fn csv(chart: &Chart) -> String {
    let table = columns(chart);
    let rows = chart.points().count();
    let mut out = table
        .iter()
        .map(|c| c.name.as_str())
        .collect::<Vec<_>>()
        .join(",");
    out.push('\n');
    for i in 0..rows {
        let row: Vec<String> = table.iter().map(|c| c.csv_cell(i)).collect();
        out.push_str(&row.join(","));
        out.push('\n');
    }
    out
}

/// A CSV cell, quoted (RFC 4180) when it needs to be.
fn quote(s: &str) -> String {
    if s.contains([',', '"', '\n']) {
        format!("\"{}\"", s.replace('"', "\"\""))
    } else {
        s.to_string()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_cell_with_a_comma_or_quote_is_quoted() {
        assert_eq!(quote("plain"), "plain");
        assert_eq!(quote("a, b"), "\"a, b\"");
        assert_eq!(quote("say \"x\""), "\"say \"\"x\"\"\"");
    }
}
