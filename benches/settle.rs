//! Engine benchmarks: one RK4 step, the step bound (allocating and in preallocated rows), 200
//! simulator steps (a step-bound re-check among them), a
//! cold settle and a warm-started settle (a 0.5 ft drag step) of the reference rig at the
//! paper's example, and the static method (`settle_static`) at the paper's 26.25 ft / 14.6 ft
//! command with each rest check: the 0.1 s real-mass hold and the rest certificate.
//! `cargo bench --bench settle` (`-- static` for the static method alone).
//! The summary lines printed at the end give the warm/cold ratio and each settle in units of
//! RK4 steps, and the medians of the static method both ways, paired in the same process.

mod common;

use common::median_time_with;
use criterion::{criterion_group, criterion_main, BatchSize, Criterion};
use dragline::model::{stable_time_step, step_bound, Drive, StepScratch};
use dragline::rig::reference_rig;
use dragline::settle::rk4::Rk4;
use dragline::settle::{Command, RestCheck, Simulator};
use dragline::statics::StaticOptions;
use std::hint::black_box;
use std::time::Duration;

const FT: f64 = 0.3048;

fn cmd(drag_ft: f64) -> Command {
    Command {
        hoist_length_m: 26.25 * FT,
        drag_length_m: drag_ft * FT,
        boom_azimuth_rad: 0.0,
        payload: None,
    }
}

fn settled() -> Simulator {
    let mut sim =
        Simulator::with_preset_name(reference_rig(), None, &cmd(14.6)).expect("reference rig");
    let r = sim.settle();
    assert!(r.converged, "the reference rig did not settle: {r:?}");
    sim
}

/// The static method at the paper's 26.25 ft / 14.6 ft command, cold (a fresh simulator, as
/// `dragline settle --method static` runs it) and warm (a 0.5 ft drag step from rest), with
/// each rest check.
fn bench_static(c: &mut Criterion, base: &Simulator) {
    let opts = StaticOptions::default();
    let fresh = || Simulator::with_preset_name(reference_rig(), None, &cmd(14.6)).expect("rig");
    let mut g = c.benchmark_group("static");
    g.sample_size(20);
    for (name, check) in [
        ("hold", RestCheck::Hold),
        ("certificate", RestCheck::Certificate),
    ] {
        g.bench_function(format!("cold_26.25ft_14.6ft_{name}"), |bch| {
            bch.iter_batched(
                fresh,
                |mut sim| {
                    let r = sim.settle_static_with(&opts, check);
                    assert!(r.converged);
                    black_box(r.steps)
                },
                BatchSize::LargeInput,
            )
        });
        g.bench_function(format!("warm_0.5ft_drag_step_{name}"), |bch| {
            bch.iter_batched(
                || {
                    let mut sim = base.clone();
                    sim.command(&cmd(14.1)).expect("valid command");
                    sim
                },
                |mut sim| {
                    let r = sim.settle_static_with(&opts, check);
                    assert!(r.converged);
                    black_box(r.steps)
                },
                BatchSize::LargeInput,
            )
        });
    }
    g.finish();
    let run = |check: RestCheck| {
        move |mut sim: Simulator| {
            assert!(sim.settle_static_with(&opts, check).converged);
        }
    };
    let n = 31;
    let cold_hold = median_time_with(n, fresh, run(RestCheck::Hold));
    let cold_cert = median_time_with(n, fresh, run(RestCheck::Certificate));
    let warm = || {
        let mut sim = base.clone();
        sim.command(&cmd(14.1)).expect("valid command");
        sim
    };
    let warm_hold = median_time_with(n, warm, run(RestCheck::Hold));
    let warm_cert = median_time_with(n, warm, run(RestCheck::Certificate));
    println!(
        "static method, median of {n} (this process): cold 26.25 ft / 14.6 ft: hold {:.3} ms, \
         certificate {:.3} ms (ratio {:.4}); warm 0.5 ft drag step: hold {:.3} ms, certificate \
         {:.3} ms (ratio {:.4})",
        cold_hold * 1e3,
        cold_cert * 1e3,
        cold_cert / cold_hold,
        warm_hold * 1e3,
        warm_cert * 1e3,
        warm_cert / warm_hold
    );
}

fn bench(c: &mut Criterion) {
    let base = settled();
    bench_static(c, &base);
    let mut g = c.benchmark_group("engine");
    g.sample_size(10)
        .measurement_time(Duration::from_secs(40))
        .warm_up_time(Duration::from_secs(3));
    // One RK4 step (four derivative evaluations) at the equilibrium.
    {
        let sys = base.sys.clone();
        let mut y = base.state().to_vec();
        let d = Drive {
            f_t: 1.0,
            ..base.current_drive()
        };
        let mut rk = Rk4::new(sys.n_states);
        let (mut a, mut b) = (sys.scratch(), sys.scratch());
        let dt = base.report().time_step.dt_s;
        g.bench_function("rk4_step", |bch| {
            bch.iter(|| black_box(rk.step(&sys, [&d, &d, &d], dt, &mut y, &mut a, &mut b)))
        });
    }
    // The step bound alone: with rows of its own and the limiting member named (what every
    // re-check did before), and in preallocated rows, named only when reported (what it does).
    {
        let sys = base.sys.clone();
        let y = base.state().to_vec();
        let d = base.current_drive();
        let safety = base.settle_spec().time_step_safety;
        g.bench_function("step_bound_allocating", |bch| {
            bch.iter(|| black_box(stable_time_step(&sys, &d, black_box(&y), safety)))
        });
        let mut sc = StepScratch::new(&sys);
        g.bench_function("step_bound_scratch", |bch| {
            bch.iter(|| black_box(step_bound(&sys, &d, black_box(&y), safety, &mut sc)))
        });
    }
    // 200 simulator steps while the drag rope reels in: the step bound is re-checked once
    // (every 200 steps, for the dump sheave's sliding split).
    g.bench_function("simulator_200_steps", |bch| {
        bch.iter_batched(
            || {
                let mut sim = base.clone();
                sim.command(&cmd(14.1)).expect("valid command");
                sim
            },
            |mut sim| {
                for _ in 0..200 {
                    sim.step();
                }
                black_box(sim.time_s())
            },
            BatchSize::LargeInput,
        )
    });
    g.bench_function("warm_settle_0.5ft_drag_step", |bch| {
        bch.iter_batched(
            || base.clone(),
            |mut sim| {
                sim.command(&cmd(14.1)).expect("valid command");
                let r = sim.settle();
                assert!(r.converged);
                black_box(r.steps)
            },
            BatchSize::LargeInput,
        )
    });
    g.bench_function("cold_settle", |bch| {
        bch.iter(|| {
            let mut sim = Simulator::with_preset_name(reference_rig(), None, &cmd(14.1))
                .expect("reference rig");
            let r = sim.settle();
            assert!(r.converged);
            black_box(r.steps)
        })
    });
    g.finish();
    let mut warm = base.clone();
    warm.command(&cmd(14.1)).expect("valid command");
    let w = warm.settle();
    let mut cold =
        Simulator::with_preset_name(reference_rig(), None, &cmd(14.1)).expect("reference rig");
    let k = cold.settle();
    println!(
        "steps per settle: warm {} ({:.2} s simulated), cold {} ({:.2} s simulated); warm/cold = {:.2}",
        w.steps,
        w.simulated_time_s,
        k.steps,
        k.simulated_time_s,
        w.steps as f64 / k.steps as f64
    );
}

criterion_group!(benches, bench);
criterion_main!(benches);
