//! The paper's three-cycle pose chart on the reference rig (`cargo bench --bench chart`):
//! hoist 31, 28.8 and 26.9 ft; drag 11 to 15 ft by 0.25 ft (51 points), static method with the
//! chart's default rest check (the rest certificate, docs/model.md §11), on rayon pools of 1 and
//! 2 threads (this machine's cores); and, as the baseline, the rig's 0.1 s real-mass rest hold
//! (`rest_hold_s: Some(0.1)`, the chart's default before the certificate) and the one-step
//! check (`Some(0.0)`), on 1.
//!
//! Criterion reports the medians; the summary printed at the end repeats them with the ratio
//! and the points' status counts.

mod common;

use common::median;
use criterion::{criterion_group, criterion_main, Criterion};
use dragline::chart::{run, Chart, ChartSpec, Status};
use dragline::rig::{reference_rig, ArtificialPreset, RigSpec};
use dragline::settle::find_preset;
use std::hint::black_box;
use std::time::{Duration, Instant};

fn chart(pool: &rayon::ThreadPool, rig: &RigSpec, preset: &ArtificialPreset) -> Chart {
    chart_held(pool, rig, preset, None)
}

fn chart_held(
    pool: &rayon::ThreadPool,
    rig: &RigSpec,
    preset: &ArtificialPreset,
    rest_hold_s: Option<f64>,
) -> Chart {
    let s = ChartSpec::paper_three_cycles(rest_hold_s);
    pool.install(|| run(rig, preset, &s, &|_| {}))
        .expect("the chart runs")
}

/// Runs of each pool size in the summary.
const RUNS: usize = 11;

/// Wall time of `f` (s).
fn time(f: impl FnOnce()) -> f64 {
    let s = Instant::now();
    f();
    s.elapsed().as_secs_f64()
}

fn bench(c: &mut Criterion) {
    let rig = reference_rig();
    let preset = find_preset(&rig, None).expect("default preset");
    let pools: Vec<(usize, rayon::ThreadPool)> = [1, 2]
        .into_iter()
        .map(|n| {
            let p = rayon::ThreadPoolBuilder::new()
                .num_threads(n)
                .build()
                .expect("thread pool");
            (n, p)
        })
        .collect();
    let mut g = c.benchmark_group("chart");
    g.sample_size(10).measurement_time(Duration::from_secs(10));
    for (n, pool) in &pools {
        g.bench_function(format!("three cycles, 51 points, {n} thread(s)"), |b| {
            b.iter(|| black_box(chart(pool, &rig, &preset)))
        });
    }
    for (name, hold) in [("0.1 s rest hold", 0.1), ("one-step rest check", 0.0)] {
        g.bench_function(
            format!("three cycles, 51 points, 1 thread(s), {name}"),
            |b| b.iter(|| black_box(chart_held(&pools[0].1, &rig, &preset, Some(hold)))),
        );
    }
    g.finish();

    let sample = chart(&pools[0].1, &rig, &preset);
    let count = |s: Status| sample.points().filter(|p| p.status == s).count();
    // Alternate the two pool sizes so that load from other work hits both alike.
    let (mut t1, mut t2) = (Vec::new(), Vec::new());
    for _ in 0..RUNS {
        t1.push(time(|| {
            black_box(chart(&pools[0].1, &rig, &preset));
        }));
        t2.push(time(|| {
            black_box(chart(&pools[1].1, &rig, &preset));
        }));
    }
    let (t1, t2) = (median(t1), median(t2));
    println!(
        "summary: three-cycle chart ({} points: {} converged, {} unreachable, {} not converged)",
        sample.points().count(),
        count(Status::Converged),
        count(Status::Unreachable),
        count(Status::NotConverged)
    );
    println!(
        "summary: median of {RUNS} alternating runs: 1 thread {:.1} ms, 2 threads {:.1} ms, ratio 1/2 threads {:.2}",
        t1 * 1e3,
        t2 * 1e3,
        t1 / t2
    );
}

criterion_group!(benches, bench);
criterion_main!(benches);
