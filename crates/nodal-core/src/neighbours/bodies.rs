//! [`Bodies`]: the connected components of the stencil graph.

use super::Neighbours;

/// The bodies of a cloud: the connected components of the stencil graph `neighbours` (nodes
/// `i`, `j` are joined when `j ∈ N(i)`), numbered from 0 in order of their lowest node.
///
/// No stencil reaches from one body into another, so every operator built on the stencils is
/// block diagonal over the bodies: the affine null space of the compatibility matrix `S`
/// (`docs/theory.md` §3), the geometric precondition and the contact between bodies are all taken
/// body by body.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Bodies {
    /// The body of every node.
    pub of: Vec<u32>,
    /// The number of bodies.
    pub count: usize,
}

impl Bodies {
    /// The connected components of `neighbours`, by depth-first search (`O(N + pairs)`).
    pub fn new(neighbours: &Neighbours) -> Self {
        let n = neighbours.node_count();
        let mut of = vec![u32::MAX; n];
        let mut count = 0;
        let mut stack = Vec::new();
        for start in 0..n {
            if of[start] != u32::MAX {
                continue;
            }
            of[start] = count;
            stack.push(start);
            while let Some(i) = stack.pop() {
                for &j in neighbours.neighbours(i) {
                    if of[j as usize] == u32::MAX {
                        of[j as usize] = count;
                        stack.push(j as usize);
                    }
                }
            }
            count += 1;
        }
        Self {
            of,
            count: count as usize,
        }
    }

    /// The nodes of every body, ascending.
    pub fn members(&self) -> Vec<Vec<usize>> {
        let mut members = vec![Vec::new(); self.count];
        for (i, &b) in self.of.iter().enumerate() {
            members[b as usize].push(i);
        }
        members
    }

    /// `Σ_{i ∈ body k} values_i` for every body `k` (summed in ascending node order, so one body
    /// gives exactly `values.iter().sum()`), e.g. the volume `V_k` of each body.
    ///
    /// # Panics
    /// If `values` does not hold one entry per node.
    pub fn sums(&self, values: &[f64]) -> Vec<f64> {
        assert_eq!(values.len(), self.of.len(), "one value per node");
        let mut sums = vec![0.0; self.count];
        for (&b, v) in self.of.iter().zip(values) {
            sums[b as usize] += v;
        }
        sums
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::neighbours::brute_force;
    use crate::Point;

    #[test]
    fn separate_clusters_are_separate_bodies() {
        let x = vec![
            Point::<2>::new(0.0, 0.0),
            Point::<2>::new(0.5, 0.0),
            Point::<2>::new(0.1, 0.0),
            Point::<2>::new(0.6, 0.0),
            Point::<2>::new(2.0, 0.0),
        ];
        let bodies = Bodies::new(&brute_force(&x, 0.12));
        assert_eq!(bodies.of, vec![0, 1, 0, 1, 2]);
        assert_eq!(bodies.count, 3);
        assert_eq!(bodies.members(), vec![vec![0, 2], vec![1, 3], vec![4]]);
        assert_eq!(bodies.sums(&[1.0, 2.0, 3.0, 4.0, 5.0]), vec![4.0, 6.0, 5.0]);
    }
}
