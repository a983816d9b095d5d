//! Static-solve benchmarks on the reference rig (`cargo bench --bench statics`):
//! - warm: from the previous equilibrium after a 0.5 ft drag step, both ways (the paper's
//!   example shortens the drag 14.6 → 14.1 ft at hoist 26.25 ft; paying out 14.1 → 14.6 ft
//!   leaves the drag rope slack in the guess, the harder case), by `solve_from` (the guess
//!   moved along the solution path, as every command and the node solve) and, for comparison,
//!   by `solve` from the unmoved guess;
//! - cold: from the slack start (`solve_cold`) at the same two points;
//! - polish: from the settled state of the dynamic simulation (Newton only);
//! - relax: dynamic relaxation (`statics::relax`, kinetic damping, strands placed at the peaks)
//!   to the rest criterion (1e-6 of the weight) on the two warm steps and the cold start at
//!   14.6 ft, and relaxation to 1e-1 finished by `solve` (the best of the tolerances the summary
//!   tries).
//!
//! Criterion reports medians (single thread); the summary printed at the end repeats them with
//! the iteration counts, and times the other relaxation variants (viscous damping, strands
//! placed never or after every step; Newton after 1, 1e-1, 1e-2 and 1e-3 of the weight).

mod common;

use common::median_time;
use criterion::{criterion_group, criterion_main, Criterion};
use dragline::model::initial::slack_state;
use dragline::model::{Drive, System};
use dragline::rig::reference_rig;
use dragline::settle::{Command, Simulator};
use dragline::statics::{
    relax, relax_then_solve, solve, solve_cold, solve_from, Damping, Placement, RelaxOptions,
    Relaxation, StaticOptions, StaticSolution,
};
use std::hint::black_box;
use std::time::Duration;

const FT: f64 = 0.3048;
const HOIST_FT: f64 = 26.25;

/// The rig held at the hoist length and drag `drag_ft`, azimuth 0.
fn drive(sys: &System, drag_ft: f64) -> Drive {
    sys.held(HOIST_FT * FT, drag_ft * FT, 0.0)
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
    let cases: [(&str, f64, f64, &StaticSolution); 2] = [
        ("shorten_0.5ft", 14.6, 14.1, &long),
        ("pay_out_0.5ft", 14.1, 14.6, &short),
    ];
    for (name, ft0, ft, from) in cases {
        let (d0, d) = (drive(&sys, ft0), drive(&sys, ft));
        g.bench_function(format!("warm_{name}"), |b| {
            b.iter(|| solve_from(&sys, &d0, black_box(&from.state), &d, &opts).expect("warm"))
        });
        g.bench_function(format!("unmoved_{name}"), |b| {
            b.iter(|| solve(&sys, &d, black_box(&from.state), &opts).expect("unmoved"))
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

    // Dynamic relaxation on the same problems: warm both ways, cold at 14.6 ft.
    let slack = slack_state(&sys, &drive(&sys, 14.6));
    let problems: [(&str, f64, &[f64]); 3] = [
        ("warm_shorten_0.5ft", 14.1, &long.state),
        ("warm_pay_out_0.5ft", 14.6, &short.state),
        ("cold_14.6ft", 14.6, &slack),
    ];
    let dr = RelaxOptions::default();
    let loose = RelaxOptions {
        tolerance: 1e-1,
        ..dr
    };
    let mut g = c.benchmark_group("relax");
    g.sample_size(10)
        .measurement_time(Duration::from_secs(3))
        .warm_up_time(Duration::from_secs(1));
    for (name, ft, from) in problems {
        let d = drive(&sys, ft);
        g.bench_function(format!("dr_{name}"), |b| {
            b.iter(|| relax(&sys, &d, black_box(from), &dr).expect("relax"))
        });
        g.bench_function(format!("dr_newton_{name}"), |b| {
            b.iter(|| relax_then_solve(&sys, &d, black_box(from), &loose, &opts).expect("dr+n"))
        });
    }
    g.finish();

    println!("\nsummary (median of 31 runs, this process):");
    let line = |name: &str, f: &dyn Fn() -> StaticSolution| {
        let sol = f();
        let t = median_time(31, || {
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
        t
    };
    let (d141, d146) = (drive(&sys, 14.1), drive(&sys, 14.6));
    let mut base = [0.0; 3];
    base[0] = line("warm 14.6 -> 14.1 ft", &|| {
        solve_from(&sys, &d146, &long.state, &d141, &opts).expect("warm")
    });
    base[1] = line("warm 14.1 -> 14.6 ft", &|| {
        solve_from(&sys, &d141, &short.state, &d146, &opts).expect("warm")
    });
    line("unmoved 14.6 -> 14.1 ft", &|| {
        solve(&sys, &d141, &long.state, &opts).expect("unmoved")
    });
    line("unmoved 14.1 -> 14.6 ft", &|| {
        solve(&sys, &d146, &short.state, &opts).expect("unmoved")
    });
    base[2] = line("cold 14.6 ft", &|| {
        solve_cold(&sys, &d146, &opts).expect("cold")
    });
    line("cold 14.1 ft", &|| {
        solve_cold(&sys, &d141, &opts).expect("cold")
    });
    line("polish settled", &|| {
        solve(&sys, &d146, &settled, &opts).expect("polish")
    });

    // Each line ends with the ratio to the static solve of the same problem, above.
    let relaxed = |name: &str, runs: usize, base: f64, f: &dyn Fn() -> Relaxation| {
        let r = f();
        let t = median_time(runs, || {
            black_box(f());
        });
        println!(
            "  {name:<50} {:>9.2} ms  {:>6} steps, {:>4} peaks, residual {:.1e}  x{:.1}",
            t * 1e3,
            r.steps,
            r.peaks,
            r.residual,
            t / base
        );
    };
    let labels = [
        "warm 14.6 -> 14.1 ft",
        "warm 14.1 -> 14.6 ft",
        "cold 14.6 ft",
    ];
    println!(
        "relaxation to 1e-6 of the weight, kinetic damping, strands placed at the peaks \
         (median of 11; x: time over the static solve's):"
    );
    for (((_, ft, from), label), t0) in problems.iter().zip(labels).zip(base) {
        let d = drive(&sys, *ft);
        relaxed(label, 11, t0, &|| {
            relax(&sys, &d, from, &dr).expect("relax")
        });
    }
    println!("relaxation then Newton (median of 11):");
    for tol in [1.0, 1e-1, 1e-2, 1e-3] {
        let o = RelaxOptions {
            tolerance: tol,
            ..dr
        };
        for (((_, ft, from), label), t0) in problems.iter().zip(labels).zip(base) {
            let d = drive(&sys, *ft);
            let f = || relax_then_solve(&sys, &d, from, &o, &opts).expect("dr+n");
            let (r, sol) = f();
            let t = median_time(11, || {
                black_box(f());
            });
            println!(
                "  {:<50} {:>9.2} ms  {:>6} steps, then {:>2} iterations (Newton {}, energy {})  \
                 x{:.1}",
                format!("to {tol:.0e}, {label}"),
                t * 1e3,
                r.steps,
                sol.iterations,
                sol.phases.newton,
                sol.phases.energy,
                t / t0
            );
        }
    }
    println!("relaxation variants to 1e-6 (median of 3):");
    let variants = [
        ("kinetic, never placed", Damping::Kinetic, Placement::Never),
        (
            "kinetic, placed every step",
            Damping::Kinetic,
            Placement::EveryStep,
        ),
        ("viscous, never placed", Damping::Viscous, Placement::Never),
        (
            "viscous, placed at the peaks",
            Damping::Viscous,
            Placement::AtPeaks,
        ),
        (
            "viscous, placed every step",
            Damping::Viscous,
            Placement::EveryStep,
        ),
    ];
    for (vname, damping, placement) in variants {
        let o = RelaxOptions {
            damping,
            placement,
            ..dr
        };
        for (((_, ft, from), label), t0) in problems.iter().zip(labels).zip(base) {
            let d = drive(&sys, *ft);
            relaxed(&format!("{vname}, {label}"), 3, t0, &|| {
                relax(&sys, &d, from, &o).expect("relax")
            });
        }
    }
}

criterion_group!(benches, bench);
criterion_main!(benches);
