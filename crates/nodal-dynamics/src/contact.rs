//! [`Contact`]: a penalty between particles of different bodies, so that bodies bounce instead
//! of passing through or merging, and between the particles and rigid [`Wall`]s.
//!
//! Particles `i`, `j` of different bodies closer than the contact distance `d` store the energy
//! `½ k_ij (d − r_ij)²`, `r_ij = |x_i − x_j|`, and repel with
//! `f_i = k_ij (d − r_ij) (x_i − x_j)/r_ij` (a conservative force: its energy joins the stored
//! energy of the balance). The pair stiffness is the softer particle's, `k_ij = min(k_i, k_j)`:
//! a penalty of the stiffer body would be stiffer than the soft one and set the time step. The pairs are
//! found on the current positions at every evaluation with a cell list of radius `d`. A wall
//! pushes a particle closer than `d/2` to it ([`walls`](crate::walls)), and a wall with friction
//! opposes its sliding ([`evaluate_friction`](Contact::evaluate_friction)). Each particle sums
//! its own pairs and walls (a gather: parallel results equal serial ones).

use rayon::prelude::*;

use nodal_core::neighbours::CellList;
use nodal_core::Point;

use crate::walls::{coulomb, penalty, Wall};

/// The contact penalty between bodies.
#[derive(Clone, Debug)]
pub struct Contact<const D: usize> {
    /// Body of each particle ([`Bodies`](nodal_core::neighbours::Bodies)).
    pub bodies: Vec<u32>,
    /// Contact distance `d`.
    pub distance: f64,
    /// Penalty stiffness `k_i` of each particle (force per length); a pair takes the smaller.
    pub stiffness: Vec<f64>,
    /// Whether particles of different bodies repel (else only the walls act): not for a
    /// single body.
    pub between_bodies: bool,
    /// The rigid walls.
    pub walls: Vec<Wall<D>>,
    /// `f_i` of the last evaluation.
    pub force: Vec<Point<D>>,
    /// Contact energy per particle (half of each pair's, all of each wall's) of the last
    /// evaluation.
    pub energy: Vec<f64>,
    /// The largest overlap of each particle with a wall of the last evaluation (0 off walls).
    pub wall_overlap: Vec<f64>,
    /// The Coulomb friction of wall `w` on particle `i` at `friction[i · walls + w]`, of the
    /// last [`evaluate_friction`](Self::evaluate_friction); empty when no wall has friction.
    pub friction: Vec<Point<D>>,
}

impl<const D: usize> Contact<D> {
    /// A contact between the `bodies` with distance `d` and the stiffness `k_i` of each
    /// particle.
    ///
    /// # Panics
    /// If `stiffness` does not have one entry per particle.
    pub fn new(bodies: Vec<u32>, distance: f64, stiffness: Vec<f64>) -> Self {
        let n = bodies.len();
        assert_eq!(stiffness.len(), n, "one stiffness per particle");
        let several = bodies.iter().any(|&b| b != bodies[0]);
        Self {
            bodies,
            distance,
            stiffness,
            between_bodies: several,
            walls: Vec::new(),
            force: vec![Point::<D>::zeros(); n],
            energy: vec![0.0; n],
            wall_overlap: vec![0.0; n],
            friction: Vec::new(),
        }
    }

    /// The same contact with the rigid `walls` too.
    pub fn with_walls(mut self, walls: Vec<Wall<D>>) -> Self {
        let rough = walls.iter().any(|w| w.friction() > 0.0);
        self.friction = if rough {
            vec![Point::<D>::zeros(); self.bodies.len() * walls.len()]
        } else {
            Vec::new()
        };
        self.walls = walls;
        self
    }

    /// `ω_c`, the frequency of one penalty spring on particles of masses `m_i`:
    /// `max_i √(k_i/m_i)` for a wall, and `√2` times it between bodies (a spring between two
    /// particles, `k (1/m_i + 1/m_j)`); 0 when nothing can touch (a single body and no wall).
    /// An estimate, not a bound: a particle pressed by several partners at once, or into two
    /// walls at an angle, has stiffer modes, which the CFL number's margin covers.
    pub fn frequency(&self, masses: &[f64]) -> f64 {
        if !self.between_bodies && self.walls.is_empty() {
            return 0.0;
        }
        let wall = self
            .stiffness
            .iter()
            .zip(masses)
            .map(|(k, m)| (k / m).sqrt())
            .fold(0.0, f64::max);
        if self.between_bodies {
            wall * std::f64::consts::SQRT_2
        } else {
            wall
        }
    }

    /// Whether some wall has friction.
    pub fn has_friction(&self) -> bool {
        !self.friction.is_empty()
    }

    /// The friction of the walls on particle `i`, `Σ_w f_t,iw`.
    pub fn friction_on(&self, i: usize) -> Point<D> {
        let w = self.walls.len();
        self.friction[i * w..(i + 1) * w].iter().sum()
    }

    /// Evaluates the walls' Coulomb friction ([`coulomb`]) on particles at positions `x` of
    /// masses `m_i` over a step `Δt`, opposing the velocity `trial(i)` each would carry into the
    /// next drift without friction; nothing when no wall has friction. A particle's walls act
    /// in turn, each on the trial velocity the walls before it left (`v* + Δt f_t / m`), so
    /// that two rough walls sharing a sliding direction cannot together reverse it.
    pub fn evaluate_friction(
        &mut self,
        x: &[Point<D>],
        trial: impl Fn(usize) -> Point<D> + Sync,
        masses: &[f64],
        dt: f64,
    ) {
        if self.friction.is_empty() {
            return;
        }
        let (walls, k, d) = (&self.walls, &self.stiffness, 0.5 * self.distance);
        self.friction
            .par_chunks_mut(walls.len())
            .enumerate()
            .for_each(|(i, forces)| {
                let mut v = trial(i);
                for (wall, f) in walls.iter().zip(forces) {
                    *f = penalty(wall, &x[i], k[i], d).map_or(Point::<D>::zeros(), |push| {
                        coulomb(wall, k[i] * push.0, &v, masses[i], dt)
                    });
                    v += *f * (dt / masses[i]);
                }
            });
    }

    /// The same contact with the walls only, the bodies not repelling each other.
    pub fn walls_only(mut self) -> Self {
        self.between_bodies = false;
        self
    }

    /// The force each wall exerts on the particles at positions `x` (its penalty, and its
    /// friction of the last [`evaluate_friction`](Self::evaluate_friction)), summed in particle
    /// order.
    pub fn wall_forces(&self, x: &[Point<D>]) -> Vec<Point<D>> {
        let d = 0.5 * self.distance;
        let count = self.walls.len();
        self.walls
            .iter()
            .enumerate()
            .map(|(w, wall)| {
                let push: Point<D> = x
                    .iter()
                    .zip(&self.stiffness)
                    .filter_map(|(xi, &k)| penalty(wall, xi, k, d).map(|(_, f, _)| f))
                    .sum();
                let friction: Point<D> = self.friction.iter().skip(w).step_by(count).sum();
                push + friction
            })
            .collect()
    }

    /// Evaluates the penalty at positions `x` (non-finite positions are skipped; the caller's
    /// checks report them). Its friction is set to zero until the next
    /// [`evaluate_friction`](Self::evaluate_friction), which needs the other forces first.
    pub fn evaluate(&mut self, x: &[Point<D>]) {
        self.friction.fill(Point::<D>::zeros());
        let (d, k) = (self.distance, &self.stiffness);
        let (bodies, walls) = (&self.bodies, &self.walls);
        let list = if self.between_bodies {
            CellList::new(x, d).ok()
        } else {
            None
        };
        self.force
            .par_iter_mut()
            .zip(self.energy.par_iter_mut())
            .zip(self.wall_overlap.par_iter_mut())
            .enumerate()
            .for_each(|(i, ((f, e), o))| {
                let mut force = Point::<D>::zeros();
                let mut energy = 0.0;
                *o = 0.0;
                for wall in walls {
                    if let Some((overlap, push, stored)) = penalty(wall, &x[i], k[i], 0.5 * d) {
                        force += push;
                        energy += stored;
                        *o = o.max(overlap);
                    }
                }
                let Some(list) = &list else {
                    (*f, *e) = (force, energy);
                    return;
                };
                list.for_each_within(&x[i], |j| {
                    let j = j as usize;
                    if bodies[j] != bodies[i] {
                        let offset = x[i] - x[j];
                        let r = offset.norm();
                        if r > 0.0 {
                            let (overlap, k) = (d - r, k[i].min(k[j]));
                            force += offset * (k * overlap / r);
                            energy += 0.25 * k * overlap * overlap;
                        }
                    }
                });
                *f = force;
                *e = energy;
            });
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nodal_core::neighbours::Bodies;

    #[test]
    fn two_separate_clusters_are_two_bodies_and_repel_only_across() {
        let x = vec![
            Point::<2>::new(0.0, 0.0),
            Point::<2>::new(0.1, 0.0),
            Point::<2>::new(0.25, 0.0),
            Point::<2>::new(0.35, 0.0),
        ];
        let nb = nodal_core::neighbours::brute_force(&x, 0.12);
        let b = Bodies::new(&nb).of;
        assert_eq!(b, vec![0, 0, 1, 1]);
        let mut contact = Contact::new(b, 0.2, vec![10.0, 30.0, 10.0, 10.0]);
        contact.evaluate(&x);
        // Only the pair (1, 2), 0.15 apart, is in contact: overlap 0.05.
        assert!((contact.force[1][0] + 0.5).abs() < 1e-12);
        assert!((contact.force[2][0] - 0.5).abs() < 1e-12);
        assert_eq!(contact.force[0], Point::<2>::zeros());
        let energy: f64 = contact.energy.iter().sum();
        assert!((energy - 0.5 * 10.0 * 0.05 * 0.05).abs() < 1e-15);
        // Forces are minus the gradient of the energy.
        let step = 1e-7;
        let mut moved = x.clone();
        moved[1][0] += step;
        let mut other = Contact::new(contact.bodies.clone(), 0.2, contact.stiffness.clone());
        other.evaluate(&moved);
        let derivative = (other.energy.iter().sum::<f64>() - energy) / step;
        assert!((derivative + contact.force[1][0]).abs() < 1e-5);
    }

    #[test]
    fn the_penalty_frequency_is_that_of_the_stiffest_spring_per_mass() {
        let masses = [1.0, 4.0, 1.0];
        // k/m = 9, 4, 16 on particles of one body: nothing to touch without a wall, √16 with one.
        let one = Contact::<2>::new(vec![0, 0, 0], 0.1, vec![9.0, 16.0, 16.0]);
        assert!(!one.between_bodies, "a single body has no pair to repel");
        assert_eq!(one.frequency(&masses), 0.0);
        let floor = Wall::new(Point::<2>::zeros(), Point::<2>::new(0.0, 1.0)).unwrap();
        assert_eq!(one.with_walls(vec![floor]).frequency(&masses), 4.0);
        // Two bodies: a pair spring between two particles, √2 times it.
        let two = Contact::<2>::new(vec![0, 0, 1], 0.1, vec![9.0, 16.0, 16.0]);
        assert!(two.between_bodies);
        assert_eq!(two.frequency(&masses), 4.0 * std::f64::consts::SQRT_2);
        let floor = Wall::new(Point::<2>::zeros(), Point::<2>::new(0.0, 1.0)).unwrap();
        assert_eq!(
            two.walls_only().with_walls(vec![floor]).frequency(&masses),
            4.0
        );
    }

    #[test]
    fn two_rough_walls_along_one_edge_stop_a_particle_without_reversing_it() {
        // A particle in the corner of a floor and a wall of a 3D box, sliding along their edge.
        let rough = |normal: Point<3>| {
            Wall::new(Point::<3>::zeros(), normal)
                .unwrap()
                .with_friction(1.0)
        };
        let walls = vec![
            rough(Point::<3>::new(0.0, 0.0, 1.0)),
            rough(Point::<3>::new(0.0, 1.0, 0.0)),
        ];
        let mut contact = Contact::<3>::new(vec![0], 0.2, vec![1e6]).with_walls(walls);
        let x = vec![Point::<3>::new(0.0, 0.05, 0.05)];
        let (v, m, dt) = (Point::<3>::new(1e-3, 0.0, 0.0), 1.0, 1e-3);
        contact.evaluate(&x);
        contact.evaluate_friction(&x, |_| v, &[m], dt);
        // Each wall alone could stop it (μ k δ = 5e4 N ≫ m |v| / Δt = 1 N): together they stop it.
        let after = v + contact.friction_on(0) * (dt / m);
        assert!(after.norm() < 1e-15, "{after}");
    }
}
