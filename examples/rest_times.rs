//! Tuning aid for the project preset: the simulated time to rest after each of the paper's four
//! moves, each started from its static equilibrium, with the project preset's rates replaced by
//! P=rope_rate,rope_crossing,rope_crossing_time,body_rate,body_crossing,body_crossing_time,
//!   rot_rate,rot_crossing,rot_crossing_time,while_moving   (1/s, 1/s, s, ..., -)
//! (body terms apply to every body; BUCKET=rate,crossing,crossing_time then overrides the
//! bucket's translation). MOVES=0,3 runs only those moves, HOIST=m another hoist length,
//! REVERSE=1 each move backwards (paying the drag out). Prints the worst time and each move's;
//! the moves run on their own threads. The shipped `project` preset:
//!   P=12,85,0.37,7,90,0.23,5.4,70,0.44,0.4 BUCKET=4.8,50,0.67 \
//!     cargo run --release --example rest_times
//! and `linear`: P=9,0,0,4,0,0,9,0,0,1 (a crossing time is needed only with a crossing rate).
//! PRESET=name starts from that preset of the rig instead (P and BUCKET then optional), e.g.
//! the Table 3 preset as shipped: PRESET=paper cargo run --release --example rest_times.
//! A move not at rest within its 10 s hold prints 99.
use dragline::rig::reference_rig;
use dragline::settle::maneuver::{PAPER_DRAG_M, PAPER_HOIST_M};
use dragline::settle::{Command, Knot, Phase, Simulator};
use dragline::statics::StaticOptions;
/// The comma-separated numbers in environment variable `name`, if it is set.
fn numbers<T: std::str::FromStr>(name: &str) -> Option<Vec<T>> {
    let v = std::env::var(name).ok()?;
    Some(
        v.split(',')
            .map(|x| {
                x.trim()
                    .parse()
                    .unwrap_or_else(|_| panic!("{name}: `{x}` is not a number"))
            })
            .collect(),
    )
}

/// Replace every member's rates by P's ten numbers (module docs).
fn set_rates(preset: &mut dragline::rig::ArtificialPreset, p: &[f64]) {
    assert_eq!(p.len(), 10, "P needs ten numbers");
    for m in preset.ropes.iter_mut() {
        m.force.rate_per_s = p[0];
        m.force.crossing_rate_per_s = p[1];
        m.force.crossing_time_s = p[2];
    }
    for m in preset.bodies.iter_mut() {
        m.force.rate_per_s = p[3];
        m.force.crossing_rate_per_s = p[4];
        m.force.crossing_time_s = p[5];
        m.moment.rate_per_s = p[6];
        m.moment.crossing_rate_per_s = p[7];
        m.moment.crossing_time_s = p[8];
    }
    preset.while_moving = p[9];
}

fn main() {
    let rig = reference_rig();
    let name = std::env::var("PRESET").ok();
    let mut preset = dragline::settle::find_preset(&rig, name.as_deref()).expect("preset");
    match numbers::<f64>("P") {
        Some(p) => set_rates(&mut preset, &p),
        None => assert!(
            name.is_some(),
            "P=ten comma-separated numbers, or PRESET=name"
        ),
    }
    // BUCKET=rate,crossing,crossing_time overrides the bucket's translation terms.
    if let Some(b) = numbers::<f64>("BUCKET") {
        assert_eq!(b.len(), 3, "BUCKET needs three numbers");
        let bucket = rig.bucket.expect("BUCKET needs a rig with a bucket");
        let m = &mut preset.bodies[bucket].force;
        m.rate_per_s = b[0];
        m.crossing_rate_per_s = b[1];
        m.crossing_time_s = b[2];
    }
    // HOIST=m changes the hoist length; REVERSE=1 pays the drag out instead (each move backwards).
    let hoist = numbers::<f64>("HOIST").map_or(PAPER_HOIST_M, |h| h[0]);
    let reverse = std::env::var_os("REVERSE").is_some();
    // MOVES=3 (or 0,2,...) runs only those moves (0-based).
    let moves: Vec<usize> =
        numbers("MOVES").unwrap_or_else(|| (0..PAPER_DRAG_M.len() - 1).collect());
    let res: Vec<f64> = std::thread::scope(|s| {
        let hs: Vec<_> = moves
            .iter()
            .map(|&i| {
                let rig = rig.clone();
                let preset = preset.clone();
                s.spawn(move || {
                    let (from, to) = if reverse {
                        (PAPER_DRAG_M[i + 1], PAPER_DRAG_M[i])
                    } else {
                        (PAPER_DRAG_M[i], PAPER_DRAG_M[i + 1])
                    };
                    let cmd = Command {
                        hoist_length_m: hoist,
                        drag_length_m: from,
                        boom_azimuth_rad: 0.0,
                        payload: None,
                    };
                    let mut sim = Simulator::new(rig, preset, &cmd).expect("simulator");
                    sim.settle_static(&StaticOptions::default());
                    let t0 = sim.time_s();
                    let k = |t: f64, d: f64| Knot {
                        t_s: t,
                        hoist_m: hoist,
                        drag_m: d,
                        azimuth_rad: 0.0,
                    };
                    sim.follow(&[k(0.0, from), k(1.0, to), k(11.0, to)])
                        .expect("paper move");
                    loop {
                        if let Phase::Rest { t_s } = sim.phase() {
                            return t_s - t0 - 1.0;
                        }
                        if sim.time_s() - t0 > 11.0 || !sim.step() {
                            return 99.0;
                        }
                    }
                })
            })
            .collect();
        hs.into_iter()
            .map(|h| h.join().expect("move thread"))
            .collect()
    });
    let worst = res.iter().cloned().fold(0.0, f64::max);
    println!(
        "{worst:.3} {:?}",
        res.iter().map(|x| format!("{x:.2}")).collect::<Vec<_>>()
    );
}
