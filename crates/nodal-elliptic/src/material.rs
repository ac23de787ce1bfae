//! Isotropic linear elastic material: [`Elasticity`] models, Voigt matrix, stress, von Mises.

use nalgebra::{DMatrix, SMatrix};

use crate::EllipticError;

/// The small-strain model.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Elasticity {
    /// 2D, `ε_zz = 0`; `σ_zz = ν(σ_xx + σ_yy)`.
    PlaneStrain,
    /// 2D, `σ_zz = 0`.
    PlaneStress,
    /// 3D.
    ThreeD,
}

impl Elasticity {
    fn name(self) -> &'static str {
        match self {
            Self::PlaneStrain => "plane-strain",
            Self::PlaneStress => "plane-stress",
            Self::ThreeD => "3D",
        }
    }

    fn dimension(self) -> usize {
        match self {
            Self::PlaneStrain | Self::PlaneStress => 2,
            Self::ThreeD => 3,
        }
    }
}

/// Voigt ordering `(row, column)` of the independent tensor components: 2D `[xx, yy, xy]`,
/// 3D `[xx, yy, zz, yz, xz, xy]`. Strains use engineering shear `γ_cd = 2 ε_cd`.
pub fn voigt_pairs(dimension: usize) -> &'static [(usize, usize)] {
    match dimension {
        2 => &[(0, 0), (1, 1), (0, 1)],
        _ => &[(0, 0), (1, 1), (2, 2), (1, 2), (0, 2), (0, 1)],
    }
}

/// An isotropic material `E`, `ν` under an [`Elasticity`] model.
///
/// In every model the in-plane (or 3D) law is `σ = λ' tr(ε) I + 2μ ε` with `μ = E / (2(1 + ν))`
/// and `λ' = λ = Eν / ((1 + ν)(1 − 2ν))` (plane strain, 3D) or `λ' = Eν / (1 − ν²)`
/// (plane stress).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Material {
    /// Young's modulus `E > 0`.
    pub young: f64,
    /// Poisson's ratio `ν ∈ (−1, 0.5)`.
    pub poisson: f64,
    /// The model.
    pub model: Elasticity,
}

impl Material {
    /// Checks `E`, `ν`, and that the model fits dimension `D`.
    ///
    /// # Errors
    /// [`EllipticError::InvalidParameter`], [`EllipticError::ModelDimension`].
    pub fn check<const D: usize>(&self) -> Result<(), EllipticError> {
        if !(self.young.is_finite() && self.young > 0.0) {
            return Err(EllipticError::InvalidParameter {
                what: "Young's modulus E",
                expected: "positive and finite",
                value: self.young,
            });
        }
        if !(self.poisson > -1.0 && self.poisson < 0.5) {
            return Err(EllipticError::InvalidParameter {
                what: "Poisson's ratio ν",
                expected: "in (−1, 0.5)",
                value: self.poisson,
            });
        }
        if self.model.dimension() != D {
            return Err(EllipticError::ModelDimension {
                model: self.model.name(),
                needed: self.model.dimension(),
                dimension: D,
            });
        }
        Ok(())
    }

    /// `(λ', μ)` of the model (type documentation).
    pub fn lame(&self) -> (f64, f64) {
        let (e, nu) = (self.young, self.poisson);
        let mu = e / (2.0 * (1.0 + nu));
        let lambda = match self.model {
            Elasticity::PlaneStress => e * nu / (1.0 - nu * nu),
            Elasticity::PlaneStrain | Elasticity::ThreeD => {
                e * nu / ((1.0 + nu) * (1.0 - 2.0 * nu))
            }
        };
        (lambda, mu)
    }

    /// The Voigt matrix `D` (`σ_v = D ε_v`, [`voigt_pairs`] ordering, engineering shear): normal
    /// block `λ' + 2μ` on the diagonal and `λ'` off it, `μ` on the shear diagonal.
    pub fn voigt_matrix(&self, dimension: usize) -> DMatrix<f64> {
        let (lambda, mu) = self.lame();
        let pairs = voigt_pairs(dimension);
        DMatrix::from_fn(pairs.len(), pairs.len(), |a, b| {
            let (normal_a, normal_b) = (pairs[a].0 == pairs[a].1, pairs[b].0 == pairs[b].1);
            match (normal_a, normal_b) {
                (true, true) => lambda + if a == b { 2.0 * mu } else { 0.0 },
                (false, false) if a == b => mu,
                _ => 0.0,
            }
        })
    }

    /// `σ = λ' tr(ε) I + 2μ ε`.
    pub fn stress<const D: usize>(&self, strain: &SMatrix<f64, D, D>) -> SMatrix<f64, D, D> {
        let (lambda, mu) = self.lame();
        SMatrix::<f64, D, D>::identity() * (lambda * strain.trace()) + strain * (2.0 * mu)
    }

    /// `σ = C : sym(∇u)` of a displacement gradient `(∇u)_cd = ∂u_c/∂x_d`, i.e.
    /// [`stress`](Self::stress) of `ε = (∇u + ∇uᵀ)/2`.
    pub fn stress_of_gradient<const D: usize>(
        &self,
        gradient: &SMatrix<f64, D, D>,
    ) -> SMatrix<f64, D, D> {
        self.stress(&((gradient + gradient.transpose()) * 0.5))
    }

    /// The out-of-plane stress: `ν(σ_xx + σ_yy)` in plane strain, 0 otherwise (in 3D it is part
    /// of `σ`).
    pub fn out_of_plane_stress<const D: usize>(&self, stress: &SMatrix<f64, D, D>) -> f64 {
        match self.model {
            Elasticity::PlaneStrain => self.poisson * stress.trace(),
            Elasticity::PlaneStress | Elasticity::ThreeD => 0.0,
        }
    }

    /// Von Mises stress `sqrt(½[(σ11 − σ22)² + (σ22 − σ33)² + (σ33 − σ11)²] + 3(σ12² + σ23² +
    /// σ13²))`, with `σ33` from [`out_of_plane_stress`](Self::out_of_plane_stress) in 2D.
    pub fn von_mises<const D: usize>(&self, stress: &SMatrix<f64, D, D>) -> f64 {
        let mut s = [[0.0; 3]; 3];
        for r in 0..D {
            for c in 0..D {
                s[r][c] = stress[(r, c)];
            }
        }
        if D == 2 {
            s[2][2] = self.out_of_plane_stress(stress);
        }
        let normal =
            (s[0][0] - s[1][1]).powi(2) + (s[1][1] - s[2][2]).powi(2) + (s[2][2] - s[0][0]).powi(2);
        let shear = s[0][1].powi(2) + s[1][2].powi(2) + s[0][2].powi(2);
        (0.5 * normal + 3.0 * shear).sqrt()
    }
}

/// The largest principal stress `σ₁`, the largest eigenvalue of the symmetric in-plane (2D) or
/// 3D tensor `stress`.
pub fn largest_principal_stress<const D: usize>(stress: &SMatrix<f64, D, D>) -> f64 {
    DMatrix::from_fn(D, D, |r, c| stress[(r, c)])
        .symmetric_eigenvalues()
        .max()
}
