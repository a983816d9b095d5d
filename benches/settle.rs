//! Engine benchmarks: one RK4 step, a cold settle and a warm-started settle (a 0.5 ft drag step)
//! of the reference rig at the paper's example. `cargo bench --bench settle`.
//! Criterion reports medians; the summary line printed at the end gives the warm/cold ratio and
//! each settle in units of RK4 steps (the baseline measured in the same process).

use criterion::{criterion_group, criterion_main, BatchSize, Criterion};
use dragline::model::Drive;
use dragline::rig::reference_rig;
use dragline::settle::rk4::Rk4;
use dragline::settle::{Command, Simulator};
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

fn bench(c: &mut Criterion) {
    let base = settled();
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
