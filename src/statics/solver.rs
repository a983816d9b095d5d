//! The static solve: damped Newton on the force balance, and a robust path for far guesses.
//!
//! - Newton: each iteration solves `J·Δz = −r` (J = ∂r/∂z, analytic, factorised by the
//!   structured solver of `linear`) and backtracks on the weighted residual norm (moments
//!   divided by each body's radius). From a settled state it converges quadratically in two or
//!   three iterations. After every step each strand's beads are placed on its discrete
//!   catenary (`Equations::place_strands`), so the step of the bodies and sheaves is Newton's on
//!   the problem with the beads eliminated: a chain moved sideways no longer stretches its stiff
//!   links by the square of the move. The line search is non-monotone: a step is measured
//!   against the largest of the last three residual norms, not the last one. Near a stiff
//!   element that is just taut the norm can stall for an iteration while the distance to the
//!   solution still falls fourfold (seen after a 0.5 ft drag step), and a monotone search
//!   refused those steps. It gives up after five iterations that do not halve the residual
//!   norm: far from the solution the bodies' own swing makes its steps poor.
//! - The robust path, for a slack cold start or when Newton gives up:
//!   1. minimise the potential energy (gravity + ½·c·K_s·max(0, e)²) by Levenberg–Marquardt:
//!      the Hessian −½(J + Jᵀ) plus μ·D (D the lumped mass matrix), μ raised until the step is
//!      positive-definite and within the caps, the strands placed after each step, steps
//!      accepted when they lower the energy, μ set from the gain ratio. An energy descent
//!      cannot run away: slack ropes fall taut and the bodies swing down to a stable pose.
//!      From a cold start it runs first with every element softened (c =
//!      `SOFT_STIFFNESS_FACTORS`, so that turning bodies do not meet 10⁷ N/m chains), then
//!      with the model's stiffness; from where Newton gave up, with the model's only (the
//!      softened minima lie far from a near guess). The sheave splits are unknowns of the
//!      energy too.
//!   2. The model's sheave equation (equal tension on both sides *at* the sheave) is not the
//!      energy's derivative (that balances the sides' *mean* tensions); the two differ by
//!      about the rope's weight. If they differ by more than 10⁻³ of the rig weight, the split
//!      is moved by Newton's step from the full Jacobian, kept in a bracket that shrinks with
//!      the sign of the tension difference, and the energy minimised again.
//!   3. Newton on the full equations polishes the result to the tolerance.
//! - Stops: a split that ends beyond its sheave's stops (`Sheave::stops`, as the dynamic model
//!   clamps it) is held at the stop, its equation replaced by u = stop, and the rest solved
//!   again; `StaticSolution::at_stop` says so.
//!
//! Every step is capped: no position or sheave split moves more than `max_step_m`, no body
//! turns more than `max_rotation_rad`.

use super::equations::{Config, Equations};
use super::linear::Structure;
use super::matrix::{BlockMatrix, Sink};
use crate::model::initial::slack_state;
use crate::model::{Drive, System, Vec3};
use nalgebra::DVector;

/// How the static solve runs. `Default` states the values used for the reference rig.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StaticOptions {
    /// Converged when the largest net force on any mass (a body moment counts as a force at
    /// the body's radius) is below this fraction of the rig's weight. Default 2e-10: the
    /// round-off floor of the reference rig's state is 0.5 to 1.5e-10 (a chain link of
    /// 4.5e6 N/m whose ends sit 5 m from the origin, stored to about 1e-15 m).
    pub tolerance: f64,
    /// Give up after this many linear solves, all phases together. Default 400.
    pub max_iterations: usize,
    /// Newton iterations `solve` tries from its guess before it takes the robust path.
    /// Default 20.
    pub newton_iterations: usize,
    /// Largest move of any position or sheave split in one iteration (m). Default 0.2 m.
    pub max_step_m: f64,
    /// Largest turn of any body in one iteration (rad). Default 0.5 rad.
    pub max_rotation_rad: f64,
}

impl Default for StaticOptions {
    fn default() -> Self {
        StaticOptions {
            tolerance: 2e-10,
            max_iterations: 400,
            newton_iterations: 20,
            max_step_m: 0.2,
            max_rotation_rad: 0.5,
        }
    }
}

/// Stiffness factors of the robust path's softened energy minimisations, before the model's.
pub const SOFT_STIFFNESS_FACTORS: [f64; 2] = [1e-2, 1e-1];

/// Smallest line-search fraction before Newton gives up.
const MIN_LINE_SEARCH: f64 = 1.0 / 1024.0;
/// Armijo constant of Newton's line search.
const ARMIJO: f64 = 1e-4;
/// Newton gives up after this many iterations that do not halve the residual norm. With
/// three, a 0.5 ft drag step from the previous equilibrium moved along its tangent
/// (`solve_from`) went down the robust path (13 iterations, 4 of them energy ones at about
/// four times Newton's cost) where Newton alone converges in 11.
const POOR_NEWTON_ITERATIONS: usize = 5;
/// Newton's line search accepts a step that lowers the largest of this many latest residual
/// norms (a non-monotone search; 1 is the classical monotone one).
const MERIT_MEMORY: usize = 3;
/// Below this relative residual Newton's failure is taken as final (round-off, not distance).
const NEAR: f64 = 1e-6;
/// Relative residual (sheave imbalance aside) at which a softened minimisation hands over (the
/// next, stiffer one starts far from its own minimum anyway).
const SOFT_TOLERANCE: f64 = 1e-3;
/// Relative residual (sheave imbalance aside) at which the model's energy minimisation hands
/// over to the sheave updates and Newton (1e-5 of the weight: within about 10 µm).
const ENERGY_TOLERANCE: f64 = 1e-5;
/// Relative sheave imbalance at which the sheave updates hand over to Newton.
const SHEAVE_TOLERANCE: f64 = 1e-3;
/// Most sheave updates of the robust path.
const MAX_SHEAVE_UPDATES: usize = 40;
/// Levenberg–Marquardt factor μ (1/s²) the energy minimisation starts with; μ·m is a spring
/// (N/m) on every mass m, and 1/s² is weak against the reference rig's softest pendulum modes.
const MU_START: f64 = 1.0;
/// Smallest Levenberg–Marquardt factor a rejected step raises μ to (1/s²).
const MU_MIN: f64 = 1e-6;
/// Levenberg–Marquardt factor past which the minimisation gives up.
const MU_MAX: f64 = 1e15;
/// Most trial steps of one energy iteration.
const MAX_TRIES: usize = 40;

/// Which way a solve went.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Phases {
    /// Newton iterations on the full equations.
    pub newton: usize,
    /// Energy-minimisation iterations.
    pub energy: usize,
    /// Sheave-split updates between energy minimisations.
    pub sheave_updates: usize,
    /// Whether the robust path ran (always for `solve_cold`; for `solve` when Newton gave up).
    pub robust: bool,
}

/// A static equilibrium.
#[derive(Debug, Clone, PartialEq)]
pub struct StaticSolution {
    /// Full state vector at rest: zero velocities and rates, element tension states at their
    /// static values, sheave slide rates zero. Usable with `Simulator::set_state` and
    /// `System::pose`.
    pub state: Vec<f64>,
    /// The same configuration as the static unknowns.
    pub config: Config,
    /// Linear solves taken, all phases together.
    pub iterations: usize,
    pub phases: Phases,
    /// Largest net force on any mass relative to the rig weight (moments at the body radius).
    pub residual: f64,
    /// The mass with that residual ("bead 3 of drag_rope", "body bucket", ...).
    pub worst_mass: String,
    /// Weight the model carries (N).
    pub weight_n: f64,
    /// Force the ropes exert on each machine point (world, N).
    pub machine_force_n: Vec<Vec3>,
    /// Per sheave: whether its split rests on a stop (`Sheave::stops`), the stop taking the
    /// tension difference; otherwise the tensions at the sheave are equal.
    pub at_stop: Vec<bool>,
    /// Relative residual at the start and after each iteration, all phases (the energy phases
    /// count the energy's split derivative in place of the sheave imbalance).
    pub history: Vec<f64>,
}

/// Why a static solve failed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum StaticError {
    #[error(
        "static solve not converged after {iterations} iterations: best residual {residual:.3e} \
         of the rig weight (largest at {worst_mass})"
    )]
    NotConverged {
        iterations: usize,
        /// Best relative residual of the full equations reached.
        residual: f64,
        /// The mass with the largest residual in the best configuration.
        worst_mass: String,
    },
    #[error("the guess has {found} numbers; the system's state has {expected}")]
    GuessLength { expected: usize, found: usize },
    #[error("the guess is not finite (state index {index})")]
    NonFiniteGuess { index: usize },
    #[error(
        "the Jacobian is singular at this state (a body or bead held by no taut element): \
         its rates cannot be found"
    )]
    Singular,
}

/// The state of one solve: where it is, what it has spent, the best it has seen.
struct Progress {
    cfg: Config,
    phases: Phases,
    iterations: usize,
    max_iterations: usize,
    history: Vec<f64>,
    /// Best relative residual of the full equations and the mass it was at.
    best: (f64, String),
    /// Sheave splits held at a stop.
    held: Vec<Option<f64>>,
}

impl Progress {
    fn new(eq: &Equations, cfg: Config, opts: &StaticOptions) -> Progress {
        let mut p = Progress {
            held: vec![None; cfg.sheave_split_m.len()],
            cfg,
            phases: Phases::default(),
            iterations: 0,
            max_iterations: opts.max_iterations,
            history: Vec::new(),
            best: (f64::INFINITY, String::new()),
        };
        let rel = p.note(eq);
        p.history.push(rel);
        p
    }

    fn spent(&self) -> bool {
        self.iterations >= self.max_iterations
    }

    /// Note the full residual of the current configuration; returns it.
    fn note(&mut self, eq: &Equations) -> f64 {
        let (worst, rel) = eq.residual(&self.cfg).worst(eq.sys);
        if rel < self.best.0 {
            self.best = (rel, worst);
        }
        rel
    }
}

/// The factor (≤ 1) that keeps an increment within the step caps.
fn step_cap(eq: &Equations, dz: &DVector<f64>, opts: &StaticOptions) -> f64 {
    let l = eq.layout;
    let mut pos: f64 = 0.0;
    let mut rot: f64 = 0.0;
    for i in 0..l.beads {
        pos = pos.max(dz.fixed_rows::<3>(l.bead(i)).norm());
    }
    for b in 0..l.bodies {
        let o = l.body(b);
        pos = pos.max(dz.fixed_rows::<3>(o).norm());
        rot = rot.max(dz.fixed_rows::<3>(o + 3).norm());
    }
    for k in 0..l.sheaves {
        pos = pos.max(dz[l.sheave(k)].abs());
    }
    (opts.max_step_m / pos)
        .min(opts.max_rotation_rad / rot)
        .min(1.0)
}

fn merit(r: &DVector<f64>, w: &DVector<f64>) -> f64 {
    r.component_mul(w).norm()
}

/// Newton on the full equations with a backtracking line search on the weighted residual
/// norm, until the tolerance (true), or a singular Jacobian, a failed line search, `max`
/// iterations or (if `impatient`) too many poor iterations (false).
fn newton(
    eq: &Equations,
    p: &mut Progress,
    opts: &StaticOptions,
    max: usize,
    impatient: bool,
) -> bool {
    let w = eq.row_scale();
    let st = Structure::new(eq.sys, eq.layout);
    let mut jac = BlockMatrix::zeros(eq.layout);
    // The full step's trial is evaluated with its Jacobian, here: it is nearly always taken,
    // and then its residual need not be evaluated twice.
    let mut trial_jac = BlockMatrix::zeros(eq.layout);
    eq.place_strands(&mut p.cfg);
    let (mut r, mut res) = eq.evaluate(&p.cfg, Some(&mut jac as &mut dyn Sink));
    let mut m = merit(&r, &w);
    let mut recent = vec![m];
    let mut poor = 0;
    for k in 0.. {
        let (worst, rel) = res.worst(eq.sys);
        if rel < p.best.0 {
            p.best = (rel, worst);
        }
        if rel <= opts.tolerance {
            return true;
        }
        if k == max || p.spent() || (impatient && poor >= POOR_NEWTON_ITERATIONS) {
            return false;
        }
        p.iterations += 1;
        p.phases.newton += 1;
        let Some(mut dz) = st.factor(&jac).and_then(|f| f.solve(&(-&r))) else {
            return false;
        };
        dz *= step_cap(eq, &dz, opts);
        let reference = recent
            .iter()
            .rev()
            .take(MERIT_MEMORY)
            .fold(m, |a, &b| a.max(b));
        let mut alpha = 1.0;
        let accepted = loop {
            let mut trial = eq.retract(&p.cfg, (&dz * alpha).as_slice());
            eq.place_strands(&mut trial);
            let sink = (alpha == 1.0).then_some(&mut trial_jac as &mut dyn Sink);
            let (rt, rest) = eq.evaluate(&trial, sink);
            let mt = merit(&rt, &w);
            if mt.is_finite() && mt <= (1.0 - ARMIJO * alpha) * reference {
                break Some((trial, rt, rest, mt));
            }
            alpha *= 0.5;
            if alpha < MIN_LINE_SEARCH {
                break None;
            }
        };
        let Some((trial, rt, rest, mt)) = accepted else {
            return false;
        };
        if mt > 0.5 * m {
            poor += 1;
        }
        p.cfg = trial;
        if alpha == 1.0 {
            std::mem::swap(&mut jac, &mut trial_jac);
            (r, res) = (rt, rest);
        } else {
            (r, res) = eq.evaluate(&p.cfg, Some(&mut jac as &mut dyn Sink));
        }
        m = merit(&r, &w);
        recent.push(m);
        p.history.push(res.relative(eq.sys));
    }
    false
}

/// Minimise the potential energy of `eq` over every unknown (sheave splits included) until
/// the residual, with the energy's split derivative in place of the sheave imbalance, is at
/// most `tolerance` (true), or the budget is spent or μ runs away (false).
fn minimise_energy(
    eq: &Equations,
    p: &mut Progress,
    opts: &StaticOptions,
    tolerance: f64,
    mu_start: f64,
) -> bool {
    let l = eq.layout;
    let st = Structure::new(eq.sys, eq.layout);
    let mut jac = BlockMatrix::zeros(l);
    let mut mu = mu_start;
    eq.place_strands(&mut p.cfg);
    let mut v = eq.energy(&p.cfg);
    loop {
        let (mut r, mut res) = eq.evaluate(&p.cfg, Some(&mut jac as &mut dyn Sink));
        // r holds −∂V/∂u in the free splits' rows, and their Jacobian rows are the energy's.
        let split = eq.energy_split_rows(&p.cfg, &mut jac);
        for (k, (dv, _)) in split.iter().enumerate() {
            if eq.held_splits[k].is_some() {
                // A held split keeps its equation u = stop, uncoupled.
                let c = l.sheave(k) - 3 * l.beads;
                let diag = jac.border[(c, c)];
                jac.bead_border.column_mut(c).fill(0.0);
                jac.border.column_mut(c).fill(0.0);
                jac.border[(c, c)] = diag;
                continue;
            }
            res.sheave_force_n[k] = *dv;
            r[l.sheave(k)] = -dv;
        }
        let rel = res.relative(eq.sys);
        if rel <= tolerance {
            return true;
        }
        if p.spent() {
            return false;
        }
        p.iterations += 1;
        p.phases.energy += 1;
        // −J in the force equations is the energy's Hessian at equilibrium, and close to it
        // elsewhere (the arm-turning terms are not symmetric away from equilibrium).
        let hess = jac.negative_symmetric_part();
        let mass = eq.mass_matrix(&p.cfg);
        let mut tries = 0;
        loop {
            tries += 1;
            if mu.is_nan() || mu >= MU_MAX || tries > MAX_TRIES {
                return false;
            }
            let mut a = hess.clone();
            a.add_scaled(mu, &mass);
            let Some(dz) = st.factor_positive_definite(&a).and_then(|f| f.solve(&r)) else {
                mu = (mu * 4.0).max(MU_MIN);
                continue;
            };
            let cap = step_cap(eq, &dz, opts);
            if cap < 1.0 {
                // Too long a step (a free bead, a slack rope): damp harder rather than shorten
                // every other part of the step with it.
                mu = (mu * 2.0 / cap).max(MU_MIN);
                continue;
            }
            let predicted = r.dot(&dz) - 0.5 * dz.dot(&hess.mul_vec(&dz));
            let mut trial = eq.retract(&p.cfg, dz.as_slice());
            eq.place_strands(&mut trial);
            let vt = eq.energy(&trial);
            let actual = v - vt;
            // Near the minimum the decrease drops below the energy's round-off: the step is
            // Newton's, and tiny; take it.
            let resolvable = predicted > 1e-11 * v.abs().max(1.0);
            if !resolvable || (actual > 0.0 && vt.is_finite()) {
                let gain = if resolvable { actual / predicted } else { 1.0 };
                mu *= (1.0 - (2.0 * gain - 1.0).powi(3)).max(1.0 / 3.0);
                p.cfg = trial;
                v = vt;
                break;
            }
            mu = (mu * 4.0).max(MU_MIN);
        }
        p.history.push(rel);
    }
}

/// The robust path from `p.cfg`: energy minimisations (first softened by each factor of `soft`,
/// then at the model's stiffness), sheave updates if needed, then Newton.
fn robust(
    sys: &System,
    drive: &Drive,
    p: &mut Progress,
    opts: &StaticOptions,
    soft: &[f64],
) -> bool {
    p.phases.robust = true;
    let exact = Equations::new(sys, drive).holding(&p.held);
    let mut mu = MU_START;
    for &c in soft {
        let soft = Equations::new(sys, drive).holding(&p.held).softened(c);
        if !minimise_energy(&soft, p, opts, SOFT_TOLERANCE, mu) {
            return false;
        }
        mu = 1e-2 * MU_START;
    }
    let l = exact.layout;
    let st = Structure::new(sys, l);
    let mut bracket: Vec<(f64, f64)> = sys
        .sheaves
        .iter()
        .map(|sh| (0.0, sh.total_length_m))
        .collect();
    let mut jac = BlockMatrix::zeros(l);
    for _ in 0..=MAX_SHEAVE_UPDATES {
        if !minimise_energy(&exact, p, opts, ENERGY_TOLERANCE, mu) {
            return false;
        }
        mu = 1e-3 * MU_START;
        let (r, res) = exact.evaluate(&p.cfg, Some(&mut jac as &mut dyn Sink));
        p.note(&exact);
        let imbalance = res
            .sheave_force_n
            .iter()
            .fold(0.0f64, |a, f| a.max(f.abs()))
            / res.weight_n;
        if imbalance <= SHEAVE_TOLERANCE || p.spent() {
            break;
        }
        p.iterations += 1;
        p.phases.sheave_updates += 1;
        let Some(step) = st.factor(&jac).and_then(|f| f.solve(&(-&r))) else {
            break;
        };
        // Each split moves by Newton's step if that stays inside its bracket, else to the
        // bracket's middle; the rest of the configuration follows Newton's step, scaled alike.
        let mut scale: f64 = 0.0;
        for (k, (lo, hi)) in bracket.iter_mut().enumerate() {
            let u = p.cfg.sheave_split_m[k];
            let s = res.sheave_force_n[k];
            // More rope on side 0 slackens it: the imbalance T₀ − T₁ falls as u grows.
            if s > 0.0 {
                *lo = lo.max(u);
            } else {
                *hi = hi.min(u);
            }
            let du = step[l.sheave(k)];
            let next = u + du;
            let target = if du * s > 0.0 && next > *lo && next < *hi {
                next
            } else {
                0.5 * (*lo + *hi)
            };
            if du != 0.0 {
                scale = scale.max(((target - u) / du).clamp(0.0, 1.0));
            }
            p.cfg.sheave_split_m[k] = target;
        }
        let mut dz = step * scale;
        for k in 0..l.sheaves {
            dz[l.sheave(k)] = 0.0;
        }
        dz *= step_cap(&exact, &dz, opts);
        p.cfg = exact.retract(&p.cfg, dz.as_slice());
    }
    let left = opts.max_iterations.saturating_sub(p.iterations);
    newton(&exact, p, opts, left, false)
}

/// A guess of the right length with finite numbers.
pub(crate) fn check_guess(sys: &System, guess: &[f64]) -> Result<(), StaticError> {
    if guess.len() != sys.n_states {
        return Err(StaticError::GuessLength {
            expected: sys.n_states,
            found: guess.len(),
        });
    }
    if let Some(index) = guess.iter().position(|x| !x.is_finite()) {
        return Err(StaticError::NonFiniteGuess { index });
    }
    Ok(())
}

/// After a converged solve: a split beyond its stop (`Sheave::stops`) is held there and the
/// rest solved again (Newton, then the robust path), as the model's stops would hold it.
fn settle_on_stops(sys: &System, drive: &Drive, p: &mut Progress, opts: &StaticOptions) -> bool {
    let mut moved = false;
    for (k, sh) in sys.sheaves.iter().enumerate() {
        let (lo, hi) = sh.stops();
        let u = p.cfg.sheave_split_m[k];
        if p.held[k].is_none() && !(lo..=hi).contains(&u) {
            let stop = u.clamp(lo, hi);
            p.held[k] = Some(stop);
            p.cfg.sheave_split_m[k] = stop;
            moved = true;
        }
    }
    if !moved {
        return true;
    }
    p.best = (f64::INFINITY, String::new());
    let eq = Equations::new(sys, drive).holding(&p.held);
    let left = opts.max_iterations.saturating_sub(p.iterations);
    let converged = newton(&eq, p, opts, left.min(opts.newton_iterations), true)
        || (!p.spent() && robust(sys, drive, p, opts, &[]));
    converged && settle_on_stops(sys, drive, p, opts)
}

fn finish(
    sys: &System,
    drive: &Drive,
    mut p: Progress,
    opts: &StaticOptions,
    converged: bool,
) -> Result<StaticSolution, StaticError> {
    let converged = converged && settle_on_stops(sys, drive, &mut p, opts);
    if !converged {
        return Err(StaticError::NotConverged {
            iterations: p.iterations,
            residual: p.best.0,
            worst_mass: p.best.1,
        });
    }
    let eq = Equations::new(sys, drive).holding(&p.held);
    let res = eq.residual(&p.cfg);
    let (worst_mass, residual) = res.worst(eq.sys);
    Ok(StaticSolution {
        state: eq.state(&p.cfg),
        config: p.cfg,
        iterations: p.iterations,
        phases: p.phases,
        residual,
        worst_mass,
        weight_n: res.weight_n,
        machine_force_n: res.machine_force_n,
        at_stop: p.held.iter().map(Option::is_some).collect(),
        history: p.history,
    })
}

/// Solve for the static equilibrium of `sys` under `drive` (its lengths and azimuth; rates and
/// f_T are ignored), starting from the configuration held in `guess`: a state vector such as a
/// settled `Simulator::state()` or a previous solution's `state` (its velocities and tension
/// states are ignored). Newton first; if it gives up, the robust path from where it stopped.
pub fn solve(
    sys: &System,
    drive: &Drive,
    guess: &[f64],
    opts: &StaticOptions,
) -> Result<StaticSolution, StaticError> {
    check_guess(sys, guess)?;
    let eq = Equations::new(sys, drive);
    let mut p = Progress::new(&eq, eq.read(guess), opts);
    let mut converged = newton(&eq, &mut p, opts, opts.newton_iterations, true);
    if !converged && !p.spent() && p.best.0 > NEAR {
        converged = robust(sys, drive, &mut p, opts, &[]);
    }
    finish(sys, drive, p, opts, converged)
}

/// The cold path: solve from `slack_state` (every body hung level facing the machine, every
/// rope slightly slack), with no settled state to start from, by the robust path with its
/// softened minimisations first. At the model's stiffness alone, the bucket's swing of about
/// 50° from level crept along the stiff chains' valley (81 energy iterations at 14.6 ft
/// drag); softened, the same start takes 36, and 100 cold starts over hoist 24 to 30 ft and
/// drag 10 to 16 ft took half the time (mean 2.6 ms against 5.2 ms, worst 3.8 ms against
/// 14.7 ms).
pub fn solve_cold(
    sys: &System,
    drive: &Drive,
    opts: &StaticOptions,
) -> Result<StaticSolution, StaticError> {
    let eq = Equations::new(sys, drive);
    let mut p = Progress::new(&eq, eq.read(&slack_state(sys, drive)), opts);
    let converged = robust(sys, drive, &mut p, opts, &SOFT_STIFFNESS_FACTORS);
    finish(sys, drive, p, opts, converged)
}
