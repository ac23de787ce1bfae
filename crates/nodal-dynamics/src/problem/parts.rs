//! [`Part`]: a node set of a problem with its own material and initial velocity — a body of a
//! multi-body problem (a soft ring dropped on a stiff block), or a region of a bonded one.

use nodal_core::Point;

use super::{InitialVelocity, NodeSet, SetupError};
use crate::material::Material;
use crate::materials::Materials;

/// Particles with their own material and, optionally, their own initial velocity.
#[derive(Clone, Debug, PartialEq)]
pub struct Part {
    /// Its particles (named: per-part metrics are reported by name).
    pub nodes: NodeSet,
    /// Their material.
    pub material: Material,
    /// Their `v(0)`; `None` keeps the problem's.
    pub initial_velocity: Option<InitialVelocity>,
}

/// The material of every one of `n` particles: that of the first of `parts` holding it, else
/// `material` (entry 0 of the table; part `k` is entry `k + 1`).
///
/// # Errors
/// [`SetupError::PartNode`] when a part holds a node past the `n` particles.
pub fn materials(material: Material, parts: &[Part], n: usize) -> Result<Materials, SetupError> {
    let mut of = vec![0u32; n];
    for (k, part) in parts.iter().enumerate().rev() {
        for &i in &part.nodes.nodes {
            *of.get_mut(i).ok_or(SetupError::PartNode {
                index: k,
                node: i,
                particles: n,
            })? = k as u32 + 1;
        }
    }
    let table = std::iter::once(material)
        .chain(parts.iter().map(|p| p.material))
        .collect();
    Ok(Materials::new(table, of))
}

/// `v_i(0)` at the `reference` positions: that of the first of `parts` holding `i` and giving
/// one, else `initial`'s (the parts' nodes are checked by [`materials`]).
pub fn initial_velocities<const D: usize>(
    initial: &InitialVelocity,
    parts: &[Part],
    reference: &[Point<D>],
) -> Vec<Point<D>> {
    let mut velocities = initial.at(reference);
    for part in parts.iter().rev() {
        if let Some(velocity) = &part.initial_velocity {
            let own = velocity.at(reference);
            for &i in &part.nodes.nodes {
                velocities[i] = own[i];
            }
        }
    }
    velocities
}

/// The label of every one of `n` particles: `k` for the first part `k` holding it, and
/// `parts.len()` for the particles of none (the labels of per-part metrics).
pub fn labels(parts: &[Part], n: usize) -> Vec<u32> {
    let mut of = vec![parts.len() as u32; n];
    for (k, part) in parts.iter().enumerate().rev() {
        for &i in part.nodes.nodes.iter().filter(|&&i| i < n) {
            of[i] = k as u32;
        }
    }
    of
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::material::MaterialModel;
    use nodal_core::expression::Expression;

    fn part(name: &str, nodes: Vec<usize>, young: f64, velocity: Option<f64>) -> Part {
        Part {
            nodes: NodeSet {
                name: Some(name.into()),
                nodes,
            },
            material: Material::from_young_poisson(MaterialModel::NeoHookean, young, 0.3, 1.0),
            initial_velocity: velocity.map(|v| {
                InitialVelocity::Field(vec![
                    Expression::parse(&v.to_string()).unwrap(),
                    Expression::parse("0").unwrap(),
                ])
            }),
        }
    }

    #[test]
    fn the_first_part_holding_a_particle_decides() {
        let base = Material::from_young_poisson(MaterialModel::NeoHookean, 1.0, 0.3, 1.0);
        let parts = [
            part("a", vec![1, 2], 10.0, Some(3.0)),
            part("b", vec![2, 3], 100.0, None),
        ];
        let m = materials(base, &parts, 5).unwrap();
        assert_eq!(m.indices(), &[0, 1, 1, 2, 0]);
        let reference = vec![Point::<2>::zeros(); 5];
        let v = initial_velocities(&InitialVelocity::Rest, &parts, &reference);
        let vx: Vec<f64> = v.iter().map(|v| v[0]).collect();
        assert_eq!(vx, vec![0.0, 3.0, 3.0, 0.0, 0.0]);
        assert_eq!(labels(&parts, 5), vec![2, 0, 0, 1, 2]);
        assert_eq!(
            materials(base, &parts, 3),
            Err(SetupError::PartNode {
                index: 1,
                node: 3,
                particles: 3
            })
        );
    }
}
