//! Dynamic relaxation: the static equilibrium as the rest point of a fictitious motion, for
//! comparison with the static solver (docs/model.md §10, "Dynamic relaxation").
//!
//! The equilibrium does not depend on the masses, so each unknown of `Equations` (bead and
//! body positions, body rotation increments, sheave splits) gets a fictitious mass from a
//! Gershgorin bound of the tangent stiffness, m_i = λ·(Δt²/2)·Σ_j |K_ij| with Δt = 1 and
//! K = −J (the analytic Jacobian; slack elements counted as just taut, `slack_as_taut`). Every
//! eigenvalue of M⁻¹K is then at most 2/λ, so leapfrog (central differences) is stable for
//! λ ≥ ½ and every mode runs at a period of a few steps or more. The bound comes out of every
//! residual evaluation (one pass over the elements gives both) and never falls between two
//! peaks: the tensions, and with them the geometric and sheave stiffnesses, grow during the
//! motion (after a 0.5 ft drag step the shortened rope pulls about 35 times the rig weight),
//! and masses taken at the peaks alone let both warm steps of docs/model.md §10 blow up
//! within 40 steps.
//!
//! ```text
//! v_{n+½} = v_{n−½} + Δt·M⁻¹·r(z_n),     z_{n+1} = z_n ⊕ Δt·v_{n+½}
//! ```
//!
//! (⊕ is `Equations::retract`: rotation vectors compose on the left). Damping is either
//! kinetic (Barnes; Topping & Khan): when the kinetic energy ½·vᵀMv falls, its peak is taken at
//! z_n − ½·v_{n−½}, the motion stopped there, the masses refreshed and the motion restarted
//! from rest; or viscous, v_{n+½} = ((1 − c/2)·v_{n−½} + M⁻¹r)/(1 + c/2) with c = 2ω and ω²
//! the Rayleigh quotient of the last step, Δzᵀ(r_n − r_{n+1})/(ΔzᵀMΔz), which tends to the
//! slowest mode's. Strands may be placed on their discrete catenary (`place_strands`) at every
//! kinetic-energy peak or after every step, or never. A sheave split that passes a stop
//! (`Sheave::stops`) is held there, as the static solver holds it.

use super::equations::{Config, Equations, Residual};
use super::matrix::Sink;
use super::solver::{check_guess, solve, StaticError, StaticOptions, StaticSolution};
use crate::model::initial::slack_state;
use crate::model::{Drive, System, Vec3};
use nalgebra::{DVector, Matrix3, RowVector3};

/// How the fictitious motion loses its energy.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Damping {
    /// Stop every velocity at each peak of the kinetic energy (Barnes).
    Kinetic,
    /// A dashpot on every unknown, c = 2ω with ω the current Rayleigh frequency.
    Viscous,
}

/// When the strands' beads are put on their discrete catenary (`Equations::place_strands`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Placement {
    /// Never: the beads relax with everything else.
    Never,
    /// At the start and at each kinetic-energy peak (and every `PEAK_FREE` steps with viscous
    /// damping), where the velocities restart from rest.
    AtPeaks,
    /// After every step; the beads then follow their ends, with no velocity of their own.
    EveryStep,
}

/// How `relax` runs. `Default` states the values measured in docs/model.md §10.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RelaxOptions {
    /// Converged when the largest net force on any mass (moments at the body radius) is below
    /// this fraction of the rig weight (`Residual::relative`). Default 1e-6, the rest criterion
    /// of docs/model.md §7.
    pub tolerance: f64,
    /// Give up after this many steps (residual evaluations). Default 1 000 000.
    pub max_steps: usize,
    /// Default `Kinetic`.
    pub damping: Damping,
    /// Default `AtPeaks`.
    pub placement: Placement,
    /// λ in m_i = λ·½·Σ_j|K_ij| (Δt = 1). Stable for λ ≥ ½; default 1.
    pub mass_factor: f64,
    /// Count slack elements as just taut in the stiffness bound (default true). Without it a
    /// slack element adds nothing to its nodes' masses, and the motion blows up when it
    /// tightens.
    pub slack_as_taut: bool,
}

impl Default for RelaxOptions {
    fn default() -> Self {
        RelaxOptions {
            tolerance: 1e-6,
            max_steps: 1_000_000,
            damping: Damping::Kinetic,
            placement: Placement::AtPeaks,
            mass_factor: 1.0,
            slack_as_taut: true,
        }
    }
}

/// With viscous damping, the strands are placed (if `AtPeaks`) and the masses refreshed every
/// this many steps.
const PEAK_FREE: usize = 200;

/// A configuration at rest by dynamic relaxation.
#[derive(Debug, Clone, PartialEq)]
pub struct Relaxation {
    /// Full state vector at rest (as `StaticSolution::state`).
    pub state: Vec<f64>,
    /// The same configuration as the static unknowns.
    pub config: Config,
    /// Steps taken (one evaluation of the residual and the stiffness bound each, and one more
    /// at each peak).
    pub steps: usize,
    /// Kinetic-energy peaks (restarts from rest); with viscous damping, mass refreshes.
    pub peaks: usize,
    /// Largest net force on any mass relative to the rig weight (moments at the body radius).
    pub residual: f64,
    /// The mass with that residual.
    pub worst_mass: String,
    /// Weight the model carries (N).
    pub weight_n: f64,
    /// Per sheave: whether its split rests on a stop.
    pub at_stop: Vec<bool>,
    /// Relative residual at the start and at each peak.
    pub history: Vec<f64>,
}

/// Absolute row sums of the Jacobian as `Equations::evaluate` writes it, each block's entries
/// added in absolute value (a bound of Σ_j |J_ij|: entries that cancel are counted twice).
#[derive(Debug, Clone, PartialEq)]
struct AbsRowSums(DVector<f64>);

impl Sink for AbsRowSums {
    fn clear(&mut self) {
        self.0.fill(0.0);
    }
    fn add_block(&mut self, row: usize, _col: usize, m: &Matrix3<f64>) {
        for r in 0..3 {
            self.0[row + r] += m[(r, 0)].abs() + m[(r, 1)].abs() + m[(r, 2)].abs();
        }
    }
    fn add_column(&mut self, row: usize, _col: usize, v: &Vec3) {
        for r in 0..3 {
            self.0[row + r] += v[r].abs();
        }
    }
    fn add_row(&mut self, row: usize, _col: usize, v: &RowVector3<f64>) {
        self.0[row] += v[0].abs() + v[1].abs() + v[2].abs();
    }
    fn add_entry(&mut self, row: usize, _col: usize, v: f64) {
        self.0[row] += v.abs();
    }
}

/// The fictitious masses `relax` starts with at `cfg` (kg for positions, kg·m² for rotations,
/// Δt = 1 s): m_i = λ·½·Σ_j|K_ij|, in the layout of the unknowns.
pub fn fictitious_masses(eq: &Equations, cfg: &Config, opts: &RelaxOptions) -> DVector<f64> {
    let mut bound = eq.clone();
    bound.slack_as_taut = opts.slack_as_taut;
    let mut sums = AbsRowSums(DVector::zeros(eq.layout.len()));
    bound.evaluate(cfg, Some(&mut sums as &mut dyn Sink));
    masses_from(&sums.0, opts)
}

/// The fictitious masses m_i = λ·½·Σ_j|K_ij| (kg for positions, kg·m² for rotations, with
/// Δt = 1 s) from a stiffness bound `sums` (N/m, N·m/rad, as `AbsRowSums`).
fn masses_from(sums: &DVector<f64>, opts: &RelaxOptions) -> DVector<f64> {
    let mut m = sums * (0.5 * opts.mass_factor);
    // An unknown no element reaches (a bead of a slack strand without `slack_as_taut`).
    let floor = 1e-9 * m.max();
    m.apply(|x| *x = x.max(floor));
    m
}

/// The motion's state: configuration, velocity and what the last evaluation gave.
struct Motion<'a> {
    sys: &'a System,
    drive: Drive,
    eq: Equations<'a>,
    slack_as_taut: bool,
    held: Vec<Option<f64>>,
    cfg: Config,
    /// Residual vector at `cfg` (N, N·m).
    r: DVector<f64>,
    res: Residual,
    /// Stiffness bound at `cfg` (N/m, N·m/rad).
    sums: AbsRowSums,
    /// Residual evaluations after a step.
    steps: usize,
    best: (f64, String),
}

impl<'a> Motion<'a> {
    fn new(sys: &'a System, drive: &Drive, cfg: Config, opts: &RelaxOptions) -> Motion<'a> {
        let mut eq = Equations::new(sys, drive);
        eq.slack_as_taut = opts.slack_as_taut;
        let n = eq.layout.len();
        Motion {
            sys,
            drive: *drive,
            slack_as_taut: opts.slack_as_taut,
            held: vec![None; sys.sheaves.len()],
            eq,
            cfg,
            r: DVector::zeros(n),
            res: Residual {
                bead_force_n: Vec::new(),
                body_force_n: Vec::new(),
                body_moment_n_m: Vec::new(),
                sheave_force_n: Vec::new(),
                machine_force_n: Vec::new(),
                weight_n: 0.0,
            },
            sums: AbsRowSums(DVector::zeros(n)),
            steps: 0,
            best: (f64::INFINITY, String::new()),
        }
    }

    /// Evaluate the residual and the stiffness bound at `cfg`; returns the relative residual.
    fn evaluate(&mut self) -> f64 {
        (self.r, self.res) = self
            .eq
            .evaluate(&self.cfg, Some(&mut self.sums as &mut dyn Sink));
        let (worst, rel) = self.res.worst(self.sys);
        if rel < self.best.0 {
            self.best = (rel, worst);
        }
        rel
    }

    /// Move by `dz` (⊕); hold any split that passes a stop and zero its velocity in `v`.
    fn advance(&mut self, dz: &DVector<f64>, v: &mut DVector<f64>) {
        self.cfg = self.eq.retract(&self.cfg, dz.as_slice());
        let mut moved = false;
        for (k, sh) in self.sys.sheaves.iter().enumerate() {
            let (lo, hi) = sh.stops();
            let u = self.cfg.sheave_split_m[k];
            if self.held[k].is_none() && !(lo..=hi).contains(&u) {
                let stop = u.clamp(lo, hi);
                self.held[k] = Some(stop);
                self.cfg.sheave_split_m[k] = stop;
                moved = true;
            }
        }
        if moved {
            self.eq = Equations::new(self.sys, &self.drive).holding(&self.held);
            self.eq.slack_as_taut = self.slack_as_taut;
        }
        for (k, h) in self.held.iter().enumerate() {
            if h.is_some() {
                v[self.eq.layout.sheave(k)] = 0.0;
            }
        }
    }

    /// Put the beads on their catenaries; they restart from rest.
    fn place(&mut self, v: &mut DVector<f64>) {
        self.eq.place_strands(&mut self.cfg);
        v.rows_mut(0, 3 * self.eq.layout.beads).fill(0.0);
    }
}

/// Relax from the configuration held in `guess` (a state vector, as for `solve`) until the
/// relative residual is at most `opts.tolerance`.
pub fn relax(
    sys: &System,
    drive: &Drive,
    guess: &[f64],
    opts: &RelaxOptions,
) -> Result<Relaxation, StaticError> {
    check_guess(sys, guess)?;
    let cfg = Equations::new(sys, drive).read(guess);
    run(Motion::new(sys, drive, cfg, opts), opts)
}

/// Relax from `slack_state` (the cold start of `solve_cold`).
pub fn relax_cold(
    sys: &System,
    drive: &Drive,
    opts: &RelaxOptions,
) -> Result<Relaxation, StaticError> {
    relax(sys, drive, &slack_state(sys, drive), opts)
}

/// Relax to `relax_opts.tolerance` (a loose one), then finish with `solve` from there.
pub fn relax_then_solve(
    sys: &System,
    drive: &Drive,
    guess: &[f64],
    relax_opts: &RelaxOptions,
    opts: &StaticOptions,
) -> Result<(Relaxation, StaticSolution), StaticError> {
    let relaxed = relax(sys, drive, guess, relax_opts)?;
    let sol = solve(sys, drive, &relaxed.state, opts)?;
    Ok((relaxed, sol))
}

fn kinetic_energy(v: &DVector<f64>, m: &DVector<f64>) -> f64 {
    0.5 * v.dot(&v.component_mul(m))
}

fn run(mut mo: Motion, opts: &RelaxOptions) -> Result<Relaxation, StaticError> {
    let n = mo.eq.layout.len();
    let mut v = DVector::zeros(n);
    if opts.placement != Placement::Never {
        mo.place(&mut v);
    }
    let mut rel = mo.evaluate();
    let mut history = vec![rel];
    let mut m = masses_from(&mo.sums.0, opts);
    let mut peaks = 0;
    // Kinetic energy of v (J); the first step after a restart is a half step.
    let mut ke = 0.0;
    let mut restart = true;
    let mut since_peak = 0;
    // Rayleigh quotient ω² of the last step (1/s², Δt = 1 s), for viscous damping.
    let mut rayleigh: f64 = 0.0;
    loop {
        if rel <= opts.tolerance {
            break;
        }
        if !rel.is_finite() || mo.steps >= opts.max_steps {
            return Err(StaticError::NotConverged {
                iterations: mo.steps,
                residual: mo.best.0,
                worst_mass: mo.best.1,
            });
        }
        // The bound follows the stiffness as tensions grow; between peaks it never falls.
        let fresh = masses_from(&mo.sums.0, opts);
        m.zip_apply(&fresh, |a, b| *a = a.max(b));
        let acc = mo.r.component_div(&m);
        since_peak += 1;
        let peak = match opts.damping {
            Damping::Kinetic => {
                let next = if restart { &acc * 0.5 } else { &v + &acc };
                let ke_next = kinetic_energy(&next, &m);
                if !restart && ke_next < ke {
                    // The peak lies about half a step back: z_n − ½·v_{n−½}.
                    mo.advance(&(&v * -0.5), &mut v);
                    true
                } else {
                    v = next;
                    ke = ke_next;
                    false
                }
            }
            Damping::Viscous => since_peak > PEAK_FREE,
        };
        if peak {
            peaks += 1;
            since_peak = 0;
            v.fill(0.0);
            if opts.placement == Placement::AtPeaks {
                mo.place(&mut v);
            }
            rel = mo.evaluate();
            m = masses_from(&mo.sums.0, opts);
            history.push(rel);
            restart = true;
            ke = 0.0;
            if opts.damping == Damping::Kinetic {
                continue;
            }
        }
        if opts.damping == Damping::Viscous {
            v = if restart {
                &acc * 0.5
            } else {
                let c = 2.0 * rayleigh.sqrt();
                (&v * (1.0 - 0.5 * c) + &acc) / (1.0 + 0.5 * c)
            };
        }
        restart = false;
        let dz = v.clone();
        let r_before = mo.r.clone();
        mo.advance(&dz, &mut v);
        if opts.placement == Placement::EveryStep {
            mo.place(&mut v);
        }
        mo.steps += 1;
        rel = mo.evaluate();
        if opts.damping == Damping::Viscous {
            // The Rayleigh quotient of the step just taken, for the next dashpot.
            let num = dz.dot(&(r_before - &mo.r));
            let den = dz.dot(&dz.component_mul(&m));
            rayleigh = if den > 0.0 {
                (num / den).clamp(0.0, 2.0)
            } else {
                0.0
            };
        }
    }
    let res = mo.eq.residual(&mo.cfg);
    let (worst_mass, residual) = res.worst(mo.sys);
    Ok(Relaxation {
        state: mo.eq.state(&mo.cfg),
        config: mo.cfg,
        steps: mo.steps,
        peaks,
        residual,
        worst_mass,
        weight_n: res.weight_n,
        at_stop: mo.held.iter().map(Option::is_some).collect(),
        history,
    })
}
