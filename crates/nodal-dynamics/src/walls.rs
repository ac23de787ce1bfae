//! [`Wall`]: a rigid, fixed, frictionless plane that the particles may not cross, and its
//! penalty ([`penalty`]), which [`Contact`](crate::Contact) applies.
//!
//! Wall `w` is the plane `(x − p_w)·n_w = 0`, `n_w` the unit normal toward the particles. A
//! particle `i` whose centre is closer to it than `d` (half the contact distance between
//! bodies: the particle's own extent, so the body's surface meets the plane) has the overlap
//! `δ_iw = d − (x_i − p_w)·n_w`, stores the energy `½ k_i δ_iw²` and is pushed by
//! `k_i δ_iw n_w`. The force derives from that energy, which joins the stored energy of the
//! balance (a fixed wall does no work).

use nodal_core::geometry::{GeometryError, HalfSpace, Sdf};
use nodal_core::Point;

/// A rigid plane: the solid half-space `{(x − p)·n < 0}` behind it, `n` toward the particles.
#[derive(Clone, Debug, PartialEq)]
pub struct Wall<const D: usize> {
    solid: HalfSpace<D>,
}

impl<const D: usize> Wall<D> {
    /// The plane through `point` with normal along `normal`, toward the particles.
    ///
    /// # Errors
    /// Those of [`HalfSpace::new`]: a non-finite point, a zero or non-finite normal.
    pub fn new(point: Point<D>, normal: Point<D>) -> Result<Self, GeometryError> {
        HalfSpace::new(point, normal).map(|solid| Self { solid })
    }

    /// The unit normal `n`, toward the particles.
    pub fn normal(&self) -> Point<D> {
        self.solid.normal()
    }

    /// `(x − p)·n`, the signed distance of `x` from the plane (positive on the particles' side).
    pub fn distance(&self, x: &Point<D>) -> f64 {
        self.solid.distance(x)
    }
}

/// The penalty of `wall` on a particle at `x` with stiffness `k` and contact distance `d`:
/// its overlap `δ = d − (x − p)·n`, force `k δ n` and energy `½ k δ²`, when `δ > 0`.
pub fn penalty<const D: usize>(
    wall: &Wall<D>,
    x: &Point<D>,
    k: f64,
    d: f64,
) -> Option<(f64, Point<D>, f64)> {
    let overlap = d - wall.distance(x);
    (overlap > 0.0).then(|| {
        (
            overlap,
            wall.normal() * (k * overlap),
            0.5 * k * overlap * overlap,
        )
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_particle_past_the_contact_distance_is_pushed_back_by_minus_the_energy_gradient() {
        let floor = Wall::new(Point::<2>::new(0.0, 0.0), Point::<2>::new(0.0, 2.0)).unwrap();
        let x = Point::<2>::new(0.3, 0.04);
        // Overlap 0.01 within the distance 0.05; none farther.
        let (overlap, force, energy) = penalty(&floor, &x, 100.0, 0.05).unwrap();
        assert!((overlap - 0.01).abs() < 1e-15);
        assert!((force[1] - 1.0).abs() < 1e-12 && force[0] == 0.0);
        assert!((energy - 0.5 * 100.0 * 1e-4).abs() < 1e-15);
        assert_eq!(
            penalty(&floor, &Point::<2>::new(0.0, 0.2), 100.0, 0.05),
            None
        );
        let step = 1e-7;
        let moved = penalty(&floor, &Point::<2>::new(0.3, 0.04 + step), 100.0, 0.05).unwrap();
        assert!(((moved.2 - energy) / step + force[1]).abs() < 1e-5);
    }
}
