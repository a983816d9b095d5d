//! Static-solve benchmarks on the reference rig (`cargo bench --bench statics`):
//! - warm: from the previous equilibrium after a 0.5 ft drag step, both ways (the paper's
//!   example shortens the drag 14.6 → 14.1 ft at hoist 26.25 ft; paying out 14.1 → 14.6 ft
//!   leaves the drag rope slack in the guess, the harder case);
//! - cold: from the slack start (`solve_cold`) at the same two points;
//! - polish: from the settled state of the dynamic simulation (Newton only).
//!
//! Criterion reports medians (single thread); the summary printed at the end repeats them with
//! the iteration counts.

use criterion::{criterion_group, criterion_main, Criterion};
use dragline::model::{Drive, System};
use dragline::rig::reference_rig;
use dragline::settle::{Command, Simulator};
use dragline::statics::{solve, solve_cold, StaticOptions, StaticSolution};
use std::hint::black_box;
use std::time::{Duration, Instant};

const FT: f64 = 0.3048;
const HOIST_FT: f64 = 26.25;

fn drive(sys: &System, drag_ft: f64) -> Drive {
    Drive {
        hoist_free_m: HOIST_FT * FT - sys.hoist_reel_offset_m,
        drag_free_m: drag_ft * FT - sys.drag_reel_offset_m,
        ..Drive::default()
    }
}

/// Median wall time (s) of `f` over `n` runs.
fn median(n: usize, mut f: impl FnMut()) -> f64 {
    let mut t: Vec<f64> = (0..n)
        .map(|_| {
            let s = Instant::now();
            f();
            s.elapsed().as_secs_f64()
        })
        .collect();
    t.sort_by(|a, b| a.total_cmp(b));
    t[n / 2]
}

fn bench(c: &mut Criterion) {
    let sys = System::new(&reference_rig(), None);
    let opts = StaticOptions::default();
    let at = |ft: f64| solve_cold(&sys, &drive(&sys, ft), &opts).expect("cold solve");
    let (long, short) = (at(14.6), at(14.1));
    let cmd = Command {
        hoist_length_m: HOIST_FT * FT,
        drag_length_m: 14.6 * FT,
        boom_azimuth_rad: 0.0,
        payload: None,
    };
    let mut sim = Simulator::with_preset_name(reference_rig(), None, &cmd).expect("simulator");
    assert!(sim.settle().converged, "the reference rig did not settle");
    let settled = sim.state().to_vec();

    let mut g = c.benchmark_group("statics");
    g.sample_size(30)
        .measurement_time(Duration::from_secs(5))
        .warm_up_time(Duration::from_secs(1));
    let cases: [(&str, f64, &StaticSolution); 2] = [
        ("warm_shorten_0.5ft", 14.1, &long),
        ("warm_pay_out_0.5ft", 14.6, &short),
    ];
    for (name, ft, from) in cases {
        let d = drive(&sys, ft);
        g.bench_function(name, |b| {
            b.iter(|| solve(&sys, &d, black_box(&from.state), &opts).expect("warm"))
        });
    }
    for ft in [14.6, 14.1] {
        let d = drive(&sys, ft);
        g.bench_function(format!("cold_{ft}ft"), |b| {
            b.iter(|| solve_cold(&sys, black_box(&d), &opts).expect("cold"))
        });
    }
    let d = drive(&sys, 14.6);
    g.bench_function("polish_settled", |b| {
        b.iter(|| solve(&sys, &d, black_box(&settled), &opts).expect("polish"))
    });
    g.finish();

    println!("\nsummary (median of 31 runs, this process):");
    let line = |name: &str, f: &dyn Fn() -> StaticSolution| {
        let sol = f();
        let t = median(31, || {
            black_box(f());
        });
        println!(
            "  {name:<22} {:>8.3} ms  {:>3} iterations (Newton {}, energy {}), residual {:.1e}",
            t * 1e3,
            sol.iterations,
            sol.phases.newton,
            sol.phases.energy,
            sol.residual
        );
    };
    let (d141, d146) = (drive(&sys, 14.1), drive(&sys, 14.6));
    line("warm 14.6 -> 14.1 ft", &|| {
        solve(&sys, &d141, &long.state, &opts).expect("warm")
    });
    line("warm 14.1 -> 14.6 ft", &|| {
        solve(&sys, &d146, &short.state, &opts).expect("warm")
    });
    line("cold 14.6 ft", &|| {
        solve_cold(&sys, &d146, &opts).expect("cold")
    });
    line("cold 14.1 ft", &|| {
        solve_cold(&sys, &d141, &opts).expect("cold")
    });
    line("polish settled", &|| {
        solve(&sys, &d146, &settled, &opts).expect("polish")
    });
}

criterion_group!(benches, bench);
criterion_main!(benches);
