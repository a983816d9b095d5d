//! The chart sweep (`dragline::chart::run`) on the paper's three cycles: the default rest check
//! of the static method (the rest certificate, docs/model.md §11, no step taken), the rig's full
//! 0.1 s real-mass hold (`rest_hold_s: Some(0.1)`) and the one-step check (`Some(0.0)`) give the
//! same statuses and poses at every point; one thread and two give identical charts (each cycle
//! is its own warm-started sequence, whatever the pool).

use dragline::chart::{run, Chart, ChartSpec, Status};
use dragline::rig::reference_rig;
use dragline::settle::find_preset;

/// Agreement of the rest checks: the hold moves a state at rest by round-off only.
const SAME_POSITION_M: f64 = 1e-9;
const SAME_ANGLE_DEG: f64 = 1e-7;

fn three_cycles(rest_hold_s: Option<f64>, threads: usize) -> Chart {
    let rig = reference_rig();
    let preset = find_preset(&rig, None).expect("preset");
    let spec = ChartSpec::paper_three_cycles(rest_hold_s);
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .expect("pool");
    pool.install(|| run(&rig, &preset, &spec, &|_| {}))
        .expect("chart")
}

/// Every point of `a` against the same point of `b`: equal statuses, and the worst bucket CG
/// (m) and carry angle (deg) differences, printed as `what`.
fn agree(a: &Chart, b: &Chart, what: &str) {
    let mut worst = (0.0f64, 0.0f64);
    for (p, q) in a.points().zip(b.points()) {
        assert_eq!(p.status, q.status, "hoist {} drag {}", p.hoist_m, p.drag_m);
        let d = (0..3)
            .map(|k| (p.bucket_cg_m[k] - q.bucket_cg_m[k]).abs())
            .fold(0.0, f64::max);
        let g = (p.carry_angle_deg - q.carry_angle_deg).abs();
        worst = (worst.0.max(d), worst.1.max(g));
    }
    assert_eq!(a.points().count(), b.points().count());
    println!("{what}: {:.2e} m, {:.2e} deg", worst.0, worst.1);
    assert!(
        worst.0 < SAME_POSITION_M && worst.1 < SAME_ANGLE_DEG,
        "{what}: {worst:?}"
    );
}

#[test]
fn certificate_one_step_and_full_hold_agree_at_every_point() {
    let certified = three_cycles(None, 2);
    let quick = three_cycles(Some(0.0), 2);
    let held = three_cycles(Some(0.1), 2);
    assert_eq!(
        certified.rest_hold_s, None,
        "the static method certifies by default"
    );
    assert_eq!(quick.rest_hold_s, Some(0.0));
    assert_eq!(held.rest_hold_s, Some(0.1));
    assert!(
        certified.points().all(|p| p.steps == 0),
        "the certificate takes no step"
    );
    assert!(quick.points().all(|p| p.steps == 1), "one RK4 step");
    assert!(
        held.points().all(|p| p.steps > 2000),
        "the 0.1 s hold is about 2,500 steps"
    );
    agree(&certified, &held, "certificate vs 0.1 s hold");
    agree(&quick, &held, "one step vs 0.1 s hold");
    let statuses: Vec<Status> = certified.points().map(|p| p.status).collect();
    assert_eq!(
        statuses.iter().filter(|s| **s == Status::Converged).count(),
        50
    );
}

#[test]
fn thread_count_does_not_change_the_chart() {
    assert_eq!(three_cycles(None, 1), three_cycles(None, 2));
}

/// The pictures' data on the paper's cycles: the carry-angle lines have no value at a refused
/// point (the line breaks there), and every tension panel's log axis ends on labelled ticks
/// that hold all its data.
#[test]
fn pictures_draw_no_value_for_refused_points_and_label_every_tension() {
    use dragline::plot::chart::{converged_runs, TensionPanel};
    let chart = three_cycles(Some(0.0), 2);
    let refused: Vec<_> = chart
        .points()
        .filter(|p| p.status != Status::Converged)
        .collect();
    assert!(
        !refused.is_empty(),
        "the paper's cycles include a refused point"
    );
    for c in &chart.cycles {
        let runs = converged_runs(&c.points, |p| p.carry_angle_deg);
        let drawn: Vec<(f64, f64)> = runs.iter().flatten().copied().collect();
        let converged = c.points.iter().filter(|p| p.status == Status::Converged);
        assert_eq!(drawn.len(), converged.count(), "hoist {}", c.hoist_m);
        for p in c.points.iter().filter(|p| p.status != Status::Converged) {
            assert!(
                drawn.iter().all(|d| d.0 != p.drag_m),
                "hoist {} drag {}: a carry angle is drawn for a {:?} point",
                c.hoist_m,
                p.drag_m,
                p.status
            );
        }
    }
    for (k, name) in chart.segment_names.iter().enumerate() {
        let panel = TensionPanel::of(&chart, k);
        let values: Vec<f64> = panel.runs.iter().flatten().flatten().map(|p| p.1).collect();
        assert!(!values.is_empty(), "{name}: no data");
        let (lo, hi) = values
            .iter()
            .fold((f64::INFINITY, 0.0f64), |(a, b), v| (a.min(*v), b.max(*v)));
        let (t0, t1) = (panel.ticks[0], panel.ticks[panel.ticks.len() - 1]);
        assert!(
            t0 <= lo && hi <= t1,
            "{name}: data {lo}..{hi} N outside the labelled ticks {:?}",
            panel.ticks
        );
        assert_eq!(panel.range, t0..t1, "{name}");
    }
}
