//! The analyses beside the settle, each on a blocking task so that neither the settle thread
//! nor the publishers wait for them: the tight line's margins after each accepted equilibrium
//! (`~/tight_line`, 2-10 ms, a few hundred in the worst case), and the payload estimated from a
//! new pair of measured tensions (`payload_estimate`, 5-30 ms). Both work on a copy of the
//! accepted equilibrium's model and state; the worker's engine is not touched. Each answer goes
//! back to the publishers' loop as a [`SideResult`]; the `<node>: tight line` and
//! `<node>: payload` diagnostics entries are made here.

use std::sync::Arc;
use std::time::Instant;

use tokio::sync::mpsc;

use crate::model::System;
use crate::node::msgs::{DiagnosticStatus, Time};
use crate::payload::{estimate, EstimateError, Measured, PayloadEstimate};
use crate::rig::RigSpec;
use crate::settle::Command;
use crate::tight_line::{margins, MarginEnd, MarginOptions, Margins, TightLine};

/// The node's accepted equilibrium, as the analyses need it.
#[derive(Debug)]
pub struct Accepted {
    /// The target's sequence number (answers for an older one are dropped).
    pub seq: u64,
    /// The command.
    pub command: Command,
    /// The command's stamp.
    pub command_stamp: Time,
    /// The rig it was settled on.
    pub rig: Arc<RigSpec>,
    /// Its loads (`None`: not assessed).
    pub tight_line: Option<TightLine>,
    /// The engine's model and state vector there (`None`: the engine has none).
    pub model: Option<Box<(System, Vec<f64>)>>,
}

/// A pair of measured tensions (N) and the later one's stamp (ns since the epoch).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TensionPair {
    /// Hoist tension, N.
    pub hoist_n: f64,
    /// Drag tension, N.
    pub drag_n: f64,
    /// The later of the two stamps.
    pub stamp_ns: i64,
}

/// An analysis's answer.
#[derive(Debug)]
pub enum SideResult {
    /// The margins of the accepted equilibrium `of`.
    Margins {
        /// The equilibrium they were computed at.
        of: Arc<Accepted>,
        /// Drag and hoist.
        margins: Box<Margins>,
        /// Wall time taken, s.
        wall_s: f64,
    },
    /// The margins of `of` could not be computed (an internal error, caught).
    MarginsFailed {
        /// The equilibrium.
        of: Arc<Accepted>,
        /// What went wrong.
        why: String,
    },
    /// A payload estimate at `of`'s command.
    Estimate {
        /// The equilibrium it was made at.
        of: Arc<Accepted>,
        /// The tensions.
        pair: TensionPair,
        /// The estimate, or why there is none.
        result: Result<Box<PayloadEstimate>, EstimateError>,
        /// Wall time taken, s.
        wall_s: f64,
    },
}

/// Computes both margins of `of` on a blocking task; `false` if `of` has no model to compute
/// them from.
pub fn spawn_margins(of: &Arc<Accepted>, tx: &mpsc::Sender<SideResult>) -> bool {
    if of.model.is_none() || of.tight_line.is_none() {
        return false;
    }
    let of = Arc::clone(of);
    let tx = tx.clone();
    tokio::task::spawn_blocking(move || {
        let Some((sys, y)) = of.model.as_deref() else {
            return;
        };
        let t0 = Instant::now();
        let c = &of.command;
        // A search that fails must not take the node down, nor stop later margins.
        let m = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
            margins(
                &of.rig,
                sys,
                (c.hoist_length_m, c.drag_length_m, c.boom_azimuth_rad),
                y,
                &MarginOptions::default(),
            )
        }));
        let wall_s = t0.elapsed().as_secs_f64();
        let answer = match m {
            Ok(m) => SideResult::Margins {
                of: Arc::clone(&of),
                margins: Box::new(m),
                wall_s,
            },
            Err(_) => SideResult::MarginsFailed {
                of: Arc::clone(&of),
                why: "the margin search failed (internal error)".into(),
            },
        };
        let _ = tx.blocking_send(answer);
    });
    true
}

/// Estimates the payload from `pair` at `of`'s command, warm from its state, on a blocking
/// task.
pub fn spawn_estimate(of: &Arc<Accepted>, pair: TensionPair, tx: &mpsc::Sender<SideResult>) {
    let of = Arc::clone(of);
    let tx = tx.clone();
    tokio::task::spawn_blocking(move || {
        let t0 = Instant::now();
        let measured = Measured {
            hoist_tension_n: pair.hoist_n,
            drag_tension_n: pair.drag_n,
            sigma_n: None,
        };
        let warm = of.model.as_deref().map(|(_, y)| y.as_slice());
        // The estimate must not take the node down: a panic is an estimate refused.
        let result = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
            estimate(&of.rig, &of.command, &measured, warm)
        }))
        .unwrap_or_else(|_| {
            Err(EstimateError::NotDetermined(
                "the estimate failed (internal error)".into(),
            ))
        })
        .map(Box::new);
        let wall_s = t0.elapsed().as_secs_f64();
        let _ = tx.blocking_send(SideResult::Estimate {
            of: Arc::clone(&of),
            pair,
            result,
            wall_s,
        });
    });
}

/// Whether a margin ends at a rating (the distances the warning compares).
fn to_a_rating(end: &MarginEnd) -> bool {
    matches!(end, MarginEnd::Rating | MarginEnd::OverNow)
}

/// The smaller of the margins that end at a rating (m), if any does.
pub fn smallest_margin(m: &Margins) -> Option<f64> {
    [&m.drag, &m.hoist]
        .into_iter()
        .filter(|x| to_a_rating(&x.end))
        .map(|x| x.margin_m)
        .reduce(f64::min)
}

/// The `<node>: tight line` entry's level, message and values for an accepted equilibrium:
/// ERROR past a rating (accepted only with `over_rating` `warn`), WARN when tight-lined
/// (load factor at least the rig's) or when the smaller margin to a rating is below
/// `warn_margin_m`, else OK. `margins`: `None` while they are being computed.
pub fn tight_line_status(
    t: Option<&TightLine>,
    margins: Option<&Margins>,
    warn_margin_m: f64,
) -> (u8, String, Vec<(&'static str, String)>) {
    let Some(t) = t else {
        return (
            DiagnosticStatus::WARN,
            "the equilibrium's loads could not be assessed (singular Jacobian)".into(),
            vec![],
        );
    };
    let mut values: Vec<(&'static str, String)> = vec![
        ("load_factor", format!("{}", t.load_factor)),
        (
            "tight_line_load_factor",
            format!("{}", t.tight_line_load_factor),
        ),
        ("largest_segment", t.largest_segment.clone()),
        ("largest_load_n", format!("{}", t.largest_load_n)),
    ];
    if let Some(h) = &t.highest_ratio {
        values.push(("highest_ratio_segment", h.segment.clone()));
        values.push(("highest_ratio_load_n", format!("{}", h.load_n)));
        values.push(("highest_ratio_rated_load_n", format!("{}", h.rated_load_n)));
        values.push(("highest_ratio", format!("{}", h.ratio)));
    }
    let margin_text = match margins {
        Some(m) => {
            for (k_m, k_end, k_seg, x) in [
                (
                    "drag_margin_m",
                    "drag_margin_end",
                    "drag_margin_segment",
                    &m.drag,
                ),
                (
                    "hoist_margin_m",
                    "hoist_margin_end",
                    "hoist_margin_segment",
                    &m.hoist,
                ),
            ] {
                values.push((k_m, format!("{}", x.margin_m)));
                values.push((k_end, crate::node::publish::margin_end_word(&x.end).into()));
                values.push((k_seg, x.segment.clone().unwrap_or_default()));
            }
            values.push(("warn_margin_m", format!("{warn_margin_m}")));
            format!(
                "margins to a rating: drag {}, hoist {}",
                margin_words(&m.drag),
                margin_words(&m.hoist)
            )
        }
        None => "margins being computed".into(),
    };
    if let Some(over) = t.over_rating() {
        return (DiagnosticStatus::ERROR, over.refusal(), values);
    }
    if t.tight {
        return (
            DiagnosticStatus::WARN,
            format!(
                "tight line: the {} carries {:.1} N, {:.1} times the weight (the rig's \
                 threshold is {}); {margin_text}",
                t.largest_segment, t.largest_load_n, t.load_factor, t.tight_line_load_factor
            ),
            values,
        );
    }
    let small = margins
        .and_then(smallest_margin)
        .filter(|m| warn_margin_m > 0.0 && *m < warn_margin_m);
    if let Some(m) = small {
        return (
            DiagnosticStatus::WARN,
            format!(
                "near a rated load: {m:.3} m of reeling in reaches it (below \
                 tight_line_warn_margin {warn_margin_m} m); {margin_text}"
            ),
            values,
        );
    }
    (
        DiagnosticStatus::OK,
        format!(
            "within the ratings, load factor {:.2}; {margin_text}",
            t.load_factor
        ),
        values,
    )
}

/// "0.412 m (rating, hoist_rope)", "1.9 m to the limit", ...
fn margin_words(m: &crate::tight_line::Margin) -> String {
    match (&m.end, &m.segment) {
        (MarginEnd::Rating | MarginEnd::OverNow, Some(s)) => format!("{:.3} m ({s})", m.margin_m),
        (MarginEnd::Limit, _) => format!("{:.3} m to the length limit, no rating", m.margin_m),
        (e, _) => format!(
            "{:.3} m ({})",
            m.margin_m,
            crate::node::publish::margin_end_word(e)
        ),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rig::reference_rig;
    use crate::statics::{solve_cold, StaticOptions};
    use crate::tight_line::assess;

    fn at(hoist: f64, drag: f64) -> (TightLine, Margins) {
        let rig = reference_rig();
        let sys = System::new(&rig, None);
        let d = sys.held(hoist, drag, 0.0);
        let y = solve_cold(&sys, &d, &StaticOptions::default())
            .expect("solves")
            .state;
        let t = assess(&rig, &sys, &d, &y).expect("assess");
        let m = margins(
            &rig,
            &sys,
            (hoist, drag, 0.0),
            &y,
            &MarginOptions::default(),
        );
        (t, m)
    }

    #[test]
    fn levels_follow_the_rating_the_load_factor_and_the_margin() {
        // Past the hoist rope's rating: ERROR, naming it.
        let (t, m) = at(8.19912, 3.3528);
        let (level, msg, _) = tight_line_status(Some(&t), Some(&m), 0.15);
        assert_eq!(level, DiagnosticStatus::ERROR, "{msg}");
        assert!(
            msg.contains("hoist_rope") && msg.contains("1500 N"),
            "{msg}"
        );
        // Hanging: OK.
        let (t, m) = at(8.001, 4.45008);
        let (level, msg, _) = tight_line_status(Some(&t), Some(&m), 0.15);
        assert_eq!(level, DiagnosticStatus::OK, "{msg}");
        // A margin below the parameter warns.
        let small = smallest_margin(&m).unwrap_or(f64::INFINITY);
        if small.is_finite() {
            let (level, msg, _) = tight_line_status(Some(&t), Some(&m), small + 0.01);
            assert_eq!(level, DiagnosticStatus::WARN, "{msg}");
        }
        let (level, _, _) = tight_line_status(None, None, 0.15);
        assert_eq!(level, DiagnosticStatus::WARN);
    }
}
