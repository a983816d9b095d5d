//! Linear solves with the structure of the static equations: the beads of each strand couple
//! only with their neighbours (a block-tridiagonal chain of 3×3 blocks) and with a small border
//! of body and sheave unknowns. Each chain is eliminated by block Thomas, the border is solved
//! densely (its Schur complement, 6 per body + 1 per sheave): about 50× fewer operations than
//! a dense LU of the reference rig's 148 unknowns.
//!
//! No pivoting across blocks: the chains' blocks are stiffness blocks (taut elements make them
//! positive definite); a chain with a singular block (a bead between two slack elements) is
//! reported singular, as it is.

use super::matrix::BlockMatrix;
use super::matrix::Layout;
use crate::model::rope::{End, LengthSource};
use crate::model::System;
use nalgebra::{Cholesky, DVector, Dyn, Matrix3, SMatrix, Vector3, LU};

/// Most border unknowns one strand couples with: two end bodies (6 each) and a sheave split.
pub const MAX_CHAIN_BORDER: usize = 13;

/// A bead's coupling with its strand's border unknowns (3 rows × `MAX_CHAIN_BORDER`).
type BorderBlock = SMatrix<f64, 3, MAX_CHAIN_BORDER>;

/// The sparsity of the static unknowns of one system.
#[derive(Debug, Clone)]
pub struct Structure {
    layout: Layout,
    /// First bead and number of beads of each strand.
    chains: Vec<(usize, usize)>,
    /// Border unknowns (relative to the border start) each chain couples with, at most
    /// `MAX_CHAIN_BORDER`.
    chain_border: Vec<Vec<usize>>,
    /// Border rows each bead couples with (relative to the border start).
    bead_border: Vec<Vec<usize>>,
}

/// How the border's Schur complement is factorised.
#[derive(Debug, Clone)]
enum Border {
    Lu(LU<f64, Dyn, Dyn>),
    Cholesky(Cholesky<f64, Dyn>),
}

/// A factorised matrix with that structure.
#[derive(Debug, Clone)]
pub struct Factors<'s> {
    s: &'s Structure,
    /// The matrix factorised (its lower blocks and border rows are read again by `solve`).
    a: &'s BlockMatrix,
    /// Per bead: the inverse of its eliminated diagonal block.
    dinv: Vec<Matrix3<f64>>,
    /// Per bead: D'⁻¹·U, U its block above the diagonal (row bead, column bead + 1).
    g: Vec<Matrix3<f64>>,
    /// Per bead: its rows of B⁻¹·C over its strand's border columns.
    x: Vec<BorderBlock>,
    border: Border,
}

/// A 3×3 block is taken as singular when its determinant is below this fraction of its
/// largest entry cubed.
const SINGULAR: f64 = 1e-14;

fn invert(m: &Matrix3<f64>) -> Option<Matrix3<f64>> {
    let scale = m.amax();
    if scale.is_nan() || scale <= 0.0 || m.determinant().abs() <= SINGULAR * scale * scale * scale {
        return None;
    }
    m.try_inverse()
}

fn push_unique(v: &mut Vec<usize>, x: usize) {
    if !v.contains(&x) {
        v.push(x);
    }
}

impl Structure {
    pub fn new(sys: &System, layout: Layout) -> Structure {
        let border0 = 3 * layout.beads;
        let mut chains = Vec::with_capacity(sys.strands.len());
        let mut chain_border = Vec::with_capacity(sys.strands.len());
        let mut bead_border = vec![Vec::new(); layout.beads];
        for s in &sys.strands {
            let (first, n) = (s.bead_index, s.particles);
            chains.push((first, n));
            let mut cols = Vec::new();
            for (e, bead) in [(&s.start, first), (&s.end, first + n.max(1) - 1)] {
                if let End::Body { body, .. } = e {
                    let o = layout.body(*body) - border0;
                    for c in o..o + 6 {
                        push_unique(&mut cols, c);
                        if n > 0 {
                            push_unique(&mut bead_border[bead], c);
                        }
                    }
                }
            }
            if let LengthSource::Sheave { sheave, .. } = s.length {
                let c = layout.sheave(sheave) - border0;
                push_unique(&mut cols, c);
                for rows in bead_border.iter_mut().skip(first).take(n) {
                    push_unique(rows, c);
                }
            }
            cols.sort_unstable();
            assert!(
                cols.len() <= MAX_CHAIN_BORDER,
                "a strand couples with {cols:?}"
            );
            chain_border.push(cols);
        }
        for v in bead_border.iter_mut() {
            v.sort_unstable();
        }
        Structure {
            layout,
            chains,
            chain_border,
            bead_border,
        }
    }

    fn border0(&self) -> usize {
        3 * self.layout.beads
    }

    fn border_len(&self) -> usize {
        self.layout.len() - self.border0()
    }

    /// Factorise `a`; `None` if a chain block or the border's Schur complement is singular.
    pub fn factor<'s>(&'s self, a: &'s BlockMatrix) -> Option<Factors<'s>> {
        self.factor_checked(a, false)
    }

    /// Factorise a symmetric `a`; `None` unless it is positive definite (every eliminated
    /// block and the Schur complement pass a Cholesky test).
    pub fn factor_positive_definite<'s>(&'s self, a: &'s BlockMatrix) -> Option<Factors<'s>> {
        self.factor_checked(a, true)
    }

    fn factor_checked<'s>(&'s self, a: &'s BlockMatrix, positive: bool) -> Option<Factors<'s>> {
        let nbead = self.layout.beads;
        let mut dinv = vec![Matrix3::zeros(); nbead];
        let mut g = vec![Matrix3::zeros(); nbead];
        let mut x = vec![BorderBlock::zeros(); nbead];
        for (ci, &(first, n)) in self.chains.iter().enumerate() {
            let cols = &self.chain_border[ci];
            // Forward elimination of the chain, its border columns alongside.
            for k in 0..n {
                let i = first + k;
                let mut d = a.diag[i];
                let mut rhs = BorderBlock::zeros();
                for (j, &c) in cols.iter().enumerate() {
                    for t in 0..3 {
                        rhs[(t, j)] = a.bead_border[(3 * i + t, c)];
                    }
                }
                if k > 0 {
                    let l = a.lower[i];
                    d -= l * g[i - 1];
                    rhs -= l * x[i - 1];
                }
                if positive && (0.5 * (d + d.transpose())).cholesky().is_none() {
                    return None;
                }
                let di = invert(&d)?;
                dinv[i] = di;
                if k + 1 < n {
                    g[i] = di * a.upper[i];
                }
                x[i] = di * rhs;
            }
            // Back substitution.
            for k in (0..n.saturating_sub(1)).rev() {
                let i = first + k;
                let below = g[i] * x[i + 1];
                x[i] -= below;
            }
        }
        // Schur complement S = F − E·B⁻¹·C, E the border rows' bead columns.
        let mut s = a.border.clone();
        for (ci, &(first, n)) in self.chains.iter().enumerate() {
            let cols = &self.chain_border[ci];
            for (i, xi) in x.iter().enumerate().skip(first).take(n) {
                for &row in &self.bead_border[i] {
                    let e = Vector3::new(
                        a.border_bead[(row, 3 * i)],
                        a.border_bead[(row, 3 * i + 1)],
                        a.border_bead[(row, 3 * i + 2)],
                    );
                    let ex = e.transpose() * xi;
                    for (j, &c) in cols.iter().enumerate() {
                        s[(row, c)] -= ex[j];
                    }
                }
            }
        }
        let border = if positive {
            Border::Cholesky((0.5 * (&s + s.transpose())).cholesky()?)
        } else {
            let lu = s.lu();
            if !lu.is_invertible() {
                return None;
            }
            Border::Lu(lu)
        };
        Some(Factors {
            s: self,
            a,
            dinv,
            g,
            x,
            border,
        })
    }
}

impl Factors<'_> {
    /// Solve A·z = b; `None` if the result is not finite.
    pub fn solve(&self, b: &DVector<f64>) -> Option<DVector<f64>> {
        let st = self.s;
        let b0 = st.border0();
        let nb = st.border_len();
        let mut z = DVector::zeros(st.layout.len());
        // y = B⁻¹·b over the beads.
        for &(first, n) in &st.chains {
            for k in 0..n {
                let i = first + k;
                let mut c: Vector3<f64> = b.fixed_rows::<3>(3 * i).into_owned();
                if k > 0 {
                    c -= self.a.lower[i] * z.fixed_rows::<3>(3 * (i - 1));
                }
                z.fixed_rows_mut::<3>(3 * i).copy_from(&(self.dinv[i] * c));
            }
            for k in (0..n.saturating_sub(1)).rev() {
                let i = first + k;
                let below: Vector3<f64> = z.fixed_rows::<3>(3 * (i + 1)).into_owned();
                let v = z.fixed_rows::<3>(3 * i) - self.g[i] * below;
                z.fixed_rows_mut::<3>(3 * i).copy_from(&v);
            }
        }
        // Border: S·z_f = b_f − E·y.
        let mut rhs = b.rows(b0, nb).into_owned();
        for &(first, n) in &st.chains {
            for i in first..first + n {
                for &row in &st.bead_border[i] {
                    for t in 0..3 {
                        rhs[row] -= self.a.border_bead[(row, 3 * i + t)] * z[3 * i + t];
                    }
                }
            }
        }
        let zf = match &self.border {
            // No bodies and no sheaves (a line between fixed points): no border to solve.
            _ if nb == 0 => rhs,
            Border::Lu(lu) => lu.solve(&rhs)?,
            Border::Cholesky(ch) => ch.solve(&rhs),
        };
        // Beads: z_b = y − B⁻¹·C·z_f.
        for (ci, &(first, n)) in st.chains.iter().enumerate() {
            let cols = &st.chain_border[ci];
            let mut zc = SMatrix::<f64, MAX_CHAIN_BORDER, 1>::zeros();
            for (j, &c) in cols.iter().enumerate() {
                zc[j] = zf[c];
            }
            for i in first..first + n {
                let v = z.fixed_rows::<3>(3 * i) - self.x[i] * zc;
                z.fixed_rows_mut::<3>(3 * i).copy_from(&v);
            }
        }
        z.rows_mut(b0, nb).copy_from(&zf);
        z.iter().all(|v| v.is_finite()).then_some(z)
    }
}
