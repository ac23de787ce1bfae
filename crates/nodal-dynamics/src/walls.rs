//! [`Wall`]: a rigid, fixed plane that the particles may not cross, its penalty ([`penalty`])
//! and its Coulomb friction ([`coulomb`]), which [`Contact`](crate::Contact) applies.
//!
//! Wall `w` is the plane `(x − p_w)·n_w = 0`, `n_w` the unit normal toward the particles. A
//! particle `i` whose centre is closer to it than `d` (half the contact distance between
//! bodies: the particle's own extent, so the body's surface meets the plane) has the overlap
//! `δ_iw = d − (x_i − p_w)·n_w`, stores the energy `½ k_i δ_iw²` and is pushed by
//! `k_i δ_iw n_w`. The force derives from that energy, which joins the stored energy of the
//! balance (a fixed wall does no work).
//!
//! A wall with a friction coefficient `μ_f` also opposes the sliding of the particles it pushes:
//! with `v*_i` the velocity particle `i` would carry into the next drift without friction (its
//! half-step velocity plus `Δt` times the acceleration of the other forces) and
//! `v*_t = v*_i − (v*_i·n_w) n_w` its tangential part, the Coulomb force is
//! `f_t = −min(μ_f k_i δ_iw, m_i |v*_t| / Δt) v*_t / |v*_t|`: at most `μ_f` times the normal
//! force, and no more than stops the sliding within the step, so a step cannot reverse it and
//! a particle that friction can hold stays put (exactly without damping and at a constant step;
//! a changing CFL step or damping leaves a relative error of the order of their change). It only dissipates (`f_t·v*_t ≤ 0`); the balance
//! counts its work as dissipated energy.

use nodal_core::geometry::{GeometryError, HalfSpace, Sdf};
use nodal_core::Point;

/// A rigid plane: the solid half-space `{(x − p)·n < 0}` behind it, `n` toward the particles.
#[derive(Clone, Debug, PartialEq)]
pub struct Wall<const D: usize> {
    solid: HalfSpace<D>,
    friction: f64,
}

impl<const D: usize> Wall<D> {
    /// The plane through `point` with normal along `normal`, toward the particles.
    ///
    /// # Errors
    /// Those of [`HalfSpace::new`]: a non-finite point, a zero or non-finite normal.
    pub fn new(point: Point<D>, normal: Point<D>) -> Result<Self, GeometryError> {
        HalfSpace::new(point, normal).map(|solid| Self {
            solid,
            friction: 0.0,
        })
    }

    /// The same wall with the Coulomb friction coefficient `μ_f` (0: frictionless).
    ///
    /// # Panics
    /// If `coefficient` is negative or not finite.
    pub fn with_friction(mut self, coefficient: f64) -> Self {
        assert!(
            coefficient.is_finite() && coefficient >= 0.0,
            "a friction coefficient is a finite number ≥ 0, not {coefficient}"
        );
        self.friction = coefficient;
        self
    }

    /// `μ_f`.
    pub fn friction(&self) -> f64 {
        self.friction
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

/// The Coulomb friction `−min(μ_f f_n, m |v_t| / Δt) v_t / |v_t|` of `wall` on a particle of
/// mass `m` that it pushes with the normal force `f_n ≥ 0`, `v` the velocity the particle would
/// carry into the next drift without friction, over a step `Δt` (`Δt = 0`: no cap); zero when
/// it does not slide.
pub fn coulomb<const D: usize>(
    wall: &Wall<D>,
    normal_force: f64,
    v: &Point<D>,
    mass: f64,
    dt: f64,
) -> Point<D> {
    let n = wall.normal();
    let tangential = v - n * v.dot(&n);
    let speed = tangential.norm();
    if speed == 0.0 || wall.friction == 0.0 {
        return Point::<D>::zeros();
    }
    let mut magnitude = wall.friction * normal_force;
    if dt > 0.0 {
        magnitude = magnitude.min(mass * speed / dt);
    }
    tangential * (-magnitude / speed)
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

    #[test]
    fn friction_opposes_sliding_up_to_mu_times_the_normal_force_and_never_reverses_it() {
        let floor = Wall::new(Point::<2>::new(0.0, 0.0), Point::<2>::new(0.0, 1.0))
            .unwrap()
            .with_friction(0.5);
        // Sliding at 2 m/s along x (and approaching at 1 m/s): μ f_n = 5 N against x.
        let v = Point::<2>::new(2.0, -1.0);
        let f = coulomb(&floor, 10.0, &v, 1.0, 1e-3);
        assert_eq!(f, Point::<2>::new(-5.0, 0.0));
        // A slow particle is only stopped: m |v_t| / Δt = 1e-3 · 1 / 1e-3 = 1 N.
        let slow = coulomb(&floor, 10.0, &Point::<2>::new(1e-3, 0.0), 1.0, 1e-3);
        assert!((slow[0] + 1.0).abs() < 1e-15 && slow[1] == 0.0);
        // Without a step there is no cap; a frictionless wall and a particle at rest: none.
        assert_eq!(
            coulomb(&floor, 10.0, &Point::<2>::new(1e-3, 0.0), 1.0, 0.0)[0],
            -5.0
        );
        assert_eq!(
            coulomb(&floor, 10.0, &Point::<2>::new(0.0, -1.0), 1.0, 1e-3),
            Point::<2>::zeros()
        );
        let smooth = Wall::new(Point::<2>::new(0.0, 0.0), Point::<2>::new(0.0, 1.0)).unwrap();
        assert_eq!(coulomb(&smooth, 10.0, &v, 1.0, 1e-3), Point::<2>::zeros());
    }
}
