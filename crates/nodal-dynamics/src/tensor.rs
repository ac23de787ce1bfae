//! The small-matrix type [`Tensor`] and its determinant and cofactor in 2D and 3D (no dimension
//! bounds on callers).

use nalgebra::SMatrix;

/// A `D × D` matrix: deformation gradients and stresses.
pub type Tensor<const D: usize> = SMatrix<f64, D, D>;

/// `det A` for `D = 2` or `3`.
pub fn determinant<const D: usize>(a: &Tensor<D>) -> f64 {
    match D {
        2 => a[(0, 0)] * a[(1, 1)] - a[(0, 1)] * a[(1, 0)],
        3 => a.column(0).dot(&a.column(1).cross(&a.column(2))),
        _ => unreachable!("nodal works in 2D and 3D"),
    }
}

/// The cofactor matrix `cof A = det(A) A⁻ᵀ` for `D = 2` or `3`.
pub fn cofactor<const D: usize>(a: &Tensor<D>) -> Tensor<D> {
    let mut c = Tensor::<D>::zeros();
    match D {
        2 => {
            c[(0, 0)] = a[(1, 1)];
            c[(0, 1)] = -a[(1, 0)];
            c[(1, 0)] = -a[(0, 1)];
            c[(1, 1)] = a[(0, 0)];
        }
        3 => {
            let columns = [a.column(0), a.column(1), a.column(2)];
            for k in 0..3 {
                let column = columns[(k + 1) % 3].cross(&columns[(k + 2) % 3]);
                c.set_column(k, &column);
            }
        }
        _ => unreachable!("nodal works in 2D and 3D"),
    }
    c
}

/// `A` embedded in 3D, the out-of-plane entry 1 in 2D (plane strain: `F_zz = 1`).
pub fn embed<const D: usize>(a: &Tensor<D>) -> Tensor<3> {
    let mut g = Tensor::<3>::identity();
    g.view_mut((0, 0), (D, D)).copy_from(a);
    g
}

/// The leading `D × D` block of `A` (the in-plane part in 2D).
pub fn restrict<const D: usize>(a: &Tensor<3>) -> Tensor<D> {
    a.fixed_view::<D, D>(0, 0).into_owned()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cofactor_is_the_determinant_times_the_inverse_transpose() {
        let a2 = Tensor::<2>::new(1.2, 0.3, -0.4, 0.9);
        let a3 = Tensor::<3>::new(1.2, 0.3, -0.4, 0.1, 0.9, 0.2, 0.5, -0.3, 1.1);
        let i2 = a2.try_inverse().unwrap().transpose() * a2.determinant();
        let i3 = a3.try_inverse().unwrap().transpose() * a3.determinant();
        assert!((cofactor(&a2) - i2).norm() < 1e-14);
        assert!((cofactor(&a3) - i3).norm() < 1e-14);
        assert!((determinant(&a2) - a2.determinant()).abs() < 1e-14);
        assert!((determinant(&a3) - a3.determinant()).abs() < 1e-14);
    }
}
