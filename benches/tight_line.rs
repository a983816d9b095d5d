//! Rated loads, margins and the payload estimate on the reference rig (`cargo bench --bench
//! tight_line`), each against the warm static solve it is built from, in the same run:
//! - `warm_solve`: the baseline, a warm solve after shortening the drag 0.5 ft (14.6 → 14.1 ft at
//!   hoist 26.25 ft, `solve_from`), as in `benches/statics.rs`;
//! - `assess`: `tight_line::assess` of the 14.1 ft equilibrium (every segment's ratio and load
//!   rates: one factorisation, two refined solves), what every converged answer now carries;
//! - `margins_hanging`: both margins from that equilibrium (the drag reaches its rating, the
//!   hoist its limit);
//! - `margin_cycle_iii`: the drag margin from hoist 26.9 ft, drag 12 ft, near the tight line;
//! - `payload_6kg`: `payload::estimate` of a 6 kg payload from its exact tensions at 14.6 ft,
//!   cold (from slack) and warm (from the empty rig's equilibrium).
//!
//! Criterion reports medians (single thread); the summary at the end gives each as a ratio to
//! the baseline.

mod common;

use common::median_time;
use criterion::{criterion_group, criterion_main, Criterion};
use dragline::model::System;
use dragline::payload::{estimate, Measured};
use dragline::rig::{reference_rig, Payload, Reel};
use dragline::settle::Command;
use dragline::statics::{solve_cold, solve_from, StaticOptions};
use dragline::tight_line::{assess, margin, margins, MarginOptions};
use std::hint::black_box;
use std::time::Duration;

const FT: f64 = 0.3048;

fn bench(c: &mut Criterion) {
    let rig = reference_rig();
    let sys = System::new(&rig, None);
    let opts = StaticOptions::default();
    let held = |h_ft: f64, d_ft: f64| sys.held(h_ft * FT, d_ft * FT, 0.0);
    let at = |h_ft: f64, d_ft: f64| {
        solve_cold(&sys, &held(h_ft, d_ft), &opts)
            .expect("cold solve")
            .state
    };
    let (long, short, near) = (at(26.25, 14.6), at(26.25, 14.1), at(26.9, 12.0));
    let mo = MarginOptions::default();
    let hanging = (26.25 * FT, 14.1 * FT, 0.0);
    let tight = (26.9 * FT, 12.0 * FT, 0.0);

    // The 6 kg payload's tensions at the measuring points, from its own equilibrium.
    let mut loaded = System::new(&rig, None);
    let six = Payload {
        mass_kg: 6.0,
        cg_m: rig.payload.cg_m,
    };
    loaded.set_payload(&six, &rig);
    let d = held(26.25, 14.6);
    let y6 = solve_cold(&loaded, &d, &opts).expect("loaded").state;
    let pose = loaded.pose(&d, &y6, &mut loaded.scratch());
    let hoist_i = rig.rope_index("hoist_rope").expect("hoist");
    let drag_i = rig.rope_index("drag_rope").expect("drag");
    let m = Measured {
        hoist_tension_n: pose.segments[hoist_i].tension_start_n,
        drag_tension_n: pose.segments[drag_i].tension_end_n,
        sigma_n: None,
    };
    let cmd = Command {
        hoist_length_m: 26.25 * FT,
        drag_length_m: 14.6 * FT,
        boom_azimuth_rad: 0.0,
        payload: None,
    };

    let mut g = c.benchmark_group("tight_line");
    g.sample_size(30)
        .measurement_time(Duration::from_secs(5))
        .warm_up_time(Duration::from_secs(1));
    let (d_long, d_short) = (held(26.25, 14.6), held(26.25, 14.1));
    g.bench_function("warm_solve", |b| {
        b.iter(|| solve_from(&sys, &d_long, black_box(&long), &d_short, &opts).expect("warm"))
    });
    g.bench_function("assess", |b| {
        b.iter(|| assess(&rig, &sys, &d_short, black_box(&short)).expect("assess"))
    });
    g.bench_function("margins_hanging", |b| {
        b.iter(|| margins(&rig, &sys, hanging, black_box(&short), &mo))
    });
    g.bench_function("margin_cycle_iii", |b| {
        b.iter(|| margin(&rig, &sys, tight, black_box(&near), Reel::Drag, &mo))
    });
    g.bench_function("payload_6kg_cold", |b| {
        b.iter(|| estimate(&rig, &cmd, black_box(&m), None).expect("estimate"))
    });
    g.bench_function("payload_6kg_warm", |b| {
        b.iter(|| estimate(&rig, &cmd, black_box(&m), Some(&long)).expect("estimate"))
    });
    g.finish();

    // The summary: medians of plain loops in this process, as ratios to the warm solve.
    let n = 41;
    let base = median_time(n, || {
        solve_from(&sys, &d_long, &long, &d_short, &opts).expect("warm");
    });
    let ms = margins(&rig, &sys, hanging, &short, &mo);
    let mt = margin(&rig, &sys, tight, &near, Reel::Drag, &mo);
    let rows: [(&str, f64, String); 5] = [
        (
            "assess",
            median_time(n, || {
                assess(&rig, &sys, &d_short, &short).expect("assess");
            }),
            String::new(),
        ),
        (
            "margins_hanging",
            median_time(n, || {
                margins(&rig, &sys, hanging, &short, &mo);
            }),
            format!(
                "drag {:?} {:.4} m in {} solves, hoist {:?} {:.4} m in {}",
                ms.drag.end,
                ms.drag.margin_m,
                ms.drag.solves,
                ms.hoist.end,
                ms.hoist.margin_m,
                ms.hoist.solves
            ),
        ),
        (
            "margin_cycle_iii",
            median_time(n, || {
                margin(&rig, &sys, tight, &near, Reel::Drag, &mo);
            }),
            format!("{:?} {:.4} m in {} solves", mt.end, mt.margin_m, mt.solves),
        ),
        (
            "payload_6kg_cold",
            median_time(n, || {
                estimate(&rig, &cmd, &m, None).expect("estimate");
            }),
            String::new(),
        ),
        (
            "payload_6kg_warm",
            median_time(n, || {
                estimate(&rig, &cmd, &m, Some(&long)).expect("estimate");
            }),
            String::new(),
        ),
    ];
    println!("\ntight_line summary (medians of {n} runs, one thread):");
    println!("  warm_solve        {:9.3} ms (baseline)", base * 1e3);
    for (name, t, note) in rows {
        println!(
            "  {name:<17} {:9.3} ms  {:6.2} x the warm solve  {note}",
            t * 1e3,
            t / base
        );
    }
}

criterion_group!(benches, bench);
criterion_main!(benches);
