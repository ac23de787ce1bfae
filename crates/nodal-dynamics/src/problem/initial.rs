//! [`InitialVelocity`]: the velocity field a run starts from.

use nodal_core::expression::Expression;
use nodal_core::Point;

use crate::material::Material;
use crate::modes::cantilever_bending;

/// The initial velocity field `v_i(0)` (prescribed components are overwritten by their values at
/// `t = 0`).
#[derive(Clone, Debug, Default, PartialEq)]
pub enum InitialVelocity {
    /// At rest.
    #[default]
    Rest,
    /// One expression of `x, y, z` per axis, evaluated at the reference positions.
    Field(Vec<Expression>),
    /// The first bending mode of a cantilever along x, deflecting along y:
    /// `v_y(X) = v_tip f(X_x − root) / f(L)` for `X_x > root`, zero elsewhere, with `f` of
    /// [`cantilever_bending`].
    CantileverBending {
        /// x of the clamped end.
        root: f64,
        /// Free length `L`.
        length: f64,
        /// Transverse velocity of the tip, `v_tip`.
        tip_velocity: f64,
    },
}

impl InitialVelocity {
    /// The [`CantileverBending`](Self::CantileverBending) mode with the tip velocity
    /// `v_tip = V_f c₀` given as a fraction `V_f` of the bulk wave speed `c₀ = √(K/ρ)` of
    /// `material` (the convention of Gray, Monaghan & Swift 2001).
    pub fn cantilever_wave_fraction(
        root: f64,
        length: f64,
        wave_fraction: f64,
        material: &Material,
    ) -> Self {
        let c0 = (material.bulk_modulus() / material.density).sqrt();
        Self::CantileverBending {
            root,
            length,
            tip_velocity: wave_fraction * c0,
        }
    }

    /// `v_i(0)` at every reference position.
    ///
    /// # Panics
    /// If a [`Field`](Self::Field) does not have `D` expressions.
    pub fn at<const D: usize>(&self, reference: &[Point<D>]) -> Vec<Point<D>> {
        match self {
            Self::Rest => vec![Point::<D>::zeros(); reference.len()],
            Self::Field(expressions) => {
                assert_eq!(expressions.len(), D, "one expression per axis");
                reference
                    .iter()
                    .map(|x| {
                        let mut at = [0.0; 4];
                        at[..D].copy_from_slice(x.as_slice());
                        Point::<D>::from_iterator(expressions.iter().map(|e| e.eval(at)))
                    })
                    .collect()
            }
            Self::CantileverBending {
                root,
                length,
                tip_velocity,
            } => {
                let shape = cantilever_bending(*length);
                reference
                    .iter()
                    .map(|x| {
                        let mut v = Point::<D>::zeros();
                        let s = x[0] - root;
                        if s > 0.0 {
                            v[1] = tip_velocity * shape(s) / shape(*length);
                        }
                        v
                    })
                    .collect()
            }
        }
    }
}
