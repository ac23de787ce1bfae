//! [`Jet`]: second-order forward-mode numbers `(f, ∇f, ∇²f)` over `(x, y, z)`.

use std::ops::{Add, Div, Mul, Neg, Sub};

use super::function::Partials2;

/// Value, gradient and Hessian of an expression at a point, w.r.t. `(x, y, z)`.
///
/// `t` is a parameter: it has zero gradient. Arithmetic on jets is exact (up to rounding) by
/// the product and quotient rules, e.g. for `f·g`:
/// `∇(fg) = f∇g + g∇f`, `∇²(fg) = f∇²g + g∇²f + ∇f∇gᵀ + ∇g∇fᵀ`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Jet {
    /// `f`
    pub value: f64,
    /// `∇f = (∂f/∂x, ∂f/∂y, ∂f/∂z)`
    pub gradient: [f64; 3],
    /// `∇²f`, `hessian[i][j] = ∂²f/∂x_i∂x_j`; exactly symmetric (every product of gradient
    /// components is formed as `g_i g_j` or `u_i v_j + v_i u_j`, which commute bitwise).
    pub hessian: [[f64; 3]; 3],
}

/// `u vᵀ + v uᵀ` scaled by `s`, added to `h`.
#[inline]
fn add_sym_outer(h: &mut [[f64; 3]; 3], s: f64, u: &[f64; 3], v: &[f64; 3]) {
    for i in 0..3 {
        for j in 0..3 {
            h[i][j] += s * (u[i] * v[j] + v[i] * u[j]);
        }
    }
}

impl Jet {
    /// The jet of a constant `c`: `(c, 0, 0)`.
    pub const fn constant(c: f64) -> Jet {
        Jet {
            value: c,
            gradient: [0.0; 3],
            hessian: [[0.0; 3]; 3],
        }
    }

    /// The jet of coordinate `axis` (`0, 1, 2` = `x, y, z`) at value `v`: `(v, e_axis, 0)`.
    ///
    /// # Panics
    /// If `axis ≥ 3`.
    pub fn variable(v: f64, axis: usize) -> Jet {
        let mut jet = Jet::constant(v);
        jet.gradient[axis] = 1.0;
        jet
    }

    /// The Laplacian `Δf = tr ∇²f = f_xx + f_yy + f_zz`.
    pub fn laplacian(&self) -> f64 {
        self.hessian[0][0] + self.hessian[1][1] + self.hessian[2][2]
    }

    /// `h ∘ f` from `(h(f), h'(f), h''(f))`: `∇(h∘f) = h'∇f`,
    /// `∇²(h∘f) = h'' ∇f∇fᵀ + h' ∇²f`.
    #[inline]
    pub(super) fn chain(self, (v, d1, d2): (f64, f64, f64)) -> Jet {
        let g = self.gradient;
        let mut out = Jet::constant(v);
        for i in 0..3 {
            out.gradient[i] = d1 * g[i];
            for j in 0..3 {
                out.hessian[i][j] = d2 * (g[i] * g[j]) + d1 * self.hessian[i][j];
            }
        }
        out
    }

    /// `h(a, b)` from its partials: `∇h = h_a∇a + h_b∇b`,
    /// `∇²h = h_aa ∇a∇aᵀ + h_ab (∇a∇bᵀ + ∇b∇aᵀ) + h_bb ∇b∇bᵀ + h_a∇²a + h_b∇²b`.
    #[inline]
    pub(super) fn chain2(a: Jet, b: Jet, p: Partials2) -> Jet {
        let (ga, gb) = (a.gradient, b.gradient);
        let mut out = Jet::constant(p.value);
        for i in 0..3 {
            out.gradient[i] = p.a * ga[i] + p.b * gb[i];
            for j in 0..3 {
                out.hessian[i][j] = p.aa * (ga[i] * ga[j])
                    + p.ab * (ga[i] * gb[j] + gb[i] * ga[j])
                    + p.bb * (gb[i] * gb[j])
                    + p.a * a.hessian[i][j]
                    + p.b * b.hessian[i][j];
            }
        }
        out
    }

    /// `fⁿ` for an integer `n`, value by `f64::powi`: `(fⁿ)' = n fⁿ⁻¹`, `(fⁿ)'' = n(n−1) fⁿ⁻²`
    /// (the factors `n`, `n − 1` make the terms exactly zero for `n = 0, 1`).
    pub fn powi(self, n: i32) -> Jet {
        let a = self.value;
        let v = a.powi(n);
        let nf = n as f64;
        let d1 = if n == 0 { 0.0 } else { nf * a.powi(n - 1) };
        let d2 = if n == 0 || n == 1 {
            0.0
        } else {
            nf * (nf - 1.0) * a.powi(n - 2)
        };
        self.chain((v, d1, d2))
    }

    /// `f^c` for a real constant `c`, value by `f64::powf`: `(f^c)' = c f^(c−1)`,
    /// `(f^c)'' = c(c−1) f^(c−2)`.
    pub fn powf(self, c: f64) -> Jet {
        let a = self.value;
        self.chain((
            a.powf(c),
            c * a.powf(c - 1.0),
            c * (c - 1.0) * a.powf(c - 2.0),
        ))
    }
}

impl Neg for Jet {
    type Output = Jet;
    /// `−f`, componentwise.
    #[inline]
    fn neg(self) -> Jet {
        let mut out = self;
        out.value = -out.value;
        out.gradient.iter_mut().for_each(|g| *g = -*g);
        out.hessian.iter_mut().flatten().for_each(|h| *h = -*h);
        out
    }
}

impl Add for Jet {
    type Output = Jet;
    /// `f + g`, componentwise.
    #[inline]
    fn add(self, o: Jet) -> Jet {
        let mut out = self;
        out.value += o.value;
        for i in 0..3 {
            out.gradient[i] += o.gradient[i];
            for j in 0..3 {
                out.hessian[i][j] += o.hessian[i][j];
            }
        }
        out
    }
}

impl Sub for Jet {
    type Output = Jet;
    /// `f − g`, componentwise.
    #[inline]
    fn sub(self, o: Jet) -> Jet {
        let mut out = self;
        out.value -= o.value;
        for i in 0..3 {
            out.gradient[i] -= o.gradient[i];
            for j in 0..3 {
                out.hessian[i][j] -= o.hessian[i][j];
            }
        }
        out
    }
}

impl Mul for Jet {
    type Output = Jet;
    /// `fg`: `∇(fg) = f∇g + g∇f`, `∇²(fg) = f∇²g + g∇²f + ∇f∇gᵀ + ∇g∇fᵀ`.
    #[inline]
    fn mul(self, o: Jet) -> Jet {
        let (f, g) = (self.value, o.value);
        let mut out = Jet::constant(f * g);
        for i in 0..3 {
            out.gradient[i] = f * o.gradient[i] + g * self.gradient[i];
            for j in 0..3 {
                out.hessian[i][j] = f * o.hessian[i][j] + g * self.hessian[i][j];
            }
        }
        add_sym_outer(&mut out.hessian, 1.0, &self.gradient, &o.gradient);
        out
    }
}

impl Div for Jet {
    type Output = Jet;
    /// `q = f/g` from `f = qg`: `∇q = (∇f − q∇g)/g`,
    /// `∇²q = (∇²f − q∇²g − ∇q∇gᵀ − ∇g∇qᵀ)/g`.
    #[inline]
    fn div(self, o: Jet) -> Jet {
        let g = o.value;
        let q = self.value / g;
        let mut out = Jet::constant(q);
        for i in 0..3 {
            out.gradient[i] = (self.gradient[i] - q * o.gradient[i]) / g;
        }
        for i in 0..3 {
            for j in 0..3 {
                out.hessian[i][j] = (self.hessian[i][j]
                    - q * o.hessian[i][j]
                    - (out.gradient[i] * o.gradient[j] + o.gradient[i] * out.gradient[j]))
                    / g;
            }
        }
        out
    }
}
