//! Timing helpers of the plain-harness summaries the benches print beside criterion's
//! figures. Each bench uses some of them.
#![allow(dead_code)]

use std::time::Instant;

/// The median of `v` (the upper middle one of an even count).
pub fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

/// Median wall time (s) of `f` over `n` runs.
pub fn median_time(n: usize, mut f: impl FnMut()) -> f64 {
    median_time_with(n, || (), |()| f())
}

/// Median wall time (s) of `f` over `n` runs, each on a fresh `setup()` (not timed).
pub fn median_time_with<T>(n: usize, mut setup: impl FnMut() -> T, mut f: impl FnMut(T)) -> f64 {
    median(
        (0..n)
            .map(|_| {
                let x = setup();
                let s = Instant::now();
                f(x);
                s.elapsed().as_secs_f64()
            })
            .collect(),
    )
}
