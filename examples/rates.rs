//! Tuning aid: linearise the FULL state derivative (beads, SLS tension states, bodies, sheave)
//! about an equilibrium with f_T = 1 and report the slowest decay rate for the project preset's
//! mass-proportional rates on ropes, body translation and body rotation.
//! Usage: rates DRAG_M [HOIST_M]
use dragline::model::System;
use dragline::rig::{reference_rig, ArtificialPreset};
use dragline::settle::{Command, Simulator};
use nalgebra::DMatrix;

fn slowest(
    sys: &mut System,
    base: &ArtificialPreset,
    d: &dragline::model::Drive,
    y0: &[f64],
    g: (f64, f64, f64),
) -> (f64, f64) {
    let mut p = base.clone();
    for m in p.ropes.iter_mut() {
        m.force.rate_per_s = g.0;
    }
    for m in p.bodies.iter_mut() {
        m.force.rate_per_s = g.1;
        m.moment.rate_per_s = g.2;
    }
    sys.set_preset(&p);
    let n = y0.len();
    let mut sc = sys.scratch();
    let mut j = DMatrix::<f64>::zeros(n, n);
    let mut fp = vec![0.0; n];
    let mut fm = vec![0.0; n];
    for q in 0..n {
        let h = 1e-7 * (1.0 + y0[q].abs());
        let mut y = y0.to_vec();
        y[q] += h;
        sys.derivative(d, &y, &mut fp, &mut sc);
        y[q] -= 2.0 * h;
        sys.derivative(d, &y, &mut fm, &mut sc);
        for i in 0..n {
            j[(i, q)] = (fp[i] - fm[i]) / (2.0 * h);
        }
    }
    let ev = j.complex_eigenvalues();
    let mut worst = f64::INFINITY;
    let mut im = 0.0;
    for e in ev.iter() {
        if e.norm() < 1e-3 {
            continue;
        } // quaternion-norm directions
        if -e.re < worst {
            worst = -e.re;
            im = e.im;
        }
    }
    (worst, im)
}

fn main() {
    let a: Vec<String> = std::env::args().collect();
    let drag: f64 = a.get(1).and_then(|s| s.parse().ok()).unwrap_or(4.45008);
    let hoist: f64 = a.get(2).and_then(|s| s.parse().ok()).unwrap_or(8.001);
    let rig = reference_rig();
    let cmd = Command {
        hoist_length_m: hoist,
        drag_length_m: drag,
        boom_azimuth_rad: 0.0,
        payload: None,
    };
    let mut sim = Simulator::with_preset_name(rig, None, &cmd).expect("sim");
    let r = sim.settle();
    eprintln!("settled {:?} in {:.2} s", r.outcome, r.simulated_time_s);
    let mut d = sim.current_drive();
    d.f_t = 1.0;
    let y0 = sim.state().to_vec();
    let base = sim.preset().clone();
    let mut sys = sim.sys.clone();
    let grid: Vec<f64> = std::env::var("GRID")
        .ok()
        .map(|s| {
            s.split(',')
                .map(|x| x.parse().expect("GRID: comma-separated numbers"))
                .collect()
        })
        .unwrap_or(vec![3.0, 5.0, 7.0, 10.0, 15.0]);
    for &g in &grid {
        let (r, im) = slowest(&mut sys, &base, &d, &y0, (g, g, g));
        println!("uniform {g}: slowest decay {r:.3}/s (imag {im:.2})");
    }
    let mut best = (0.0, 0.0, 0.0, 0.0);
    for &gr in &grid {
        for &gb in &grid {
            for &gw in &grid {
                let (r, _) = slowest(&mut sys, &base, &d, &y0, (gr, gb, gw));
                println!("rope {gr} body {gb} rot {gw}: {r:.3}");
                if r > best.0 {
                    best = (r, gr, gb, gw);
                }
            }
        }
    }
    println!(
        "best: decay {:.3}/s at rope {} body {} rot {}",
        best.0, best.1, best.2, best.3
    );
}
