//! A spatial hash of accepted points, for samplers that enforce a minimal distance.

use std::collections::HashMap;

use crate::Point;

/// Points kept with pairwise distances `≥ r`, bucketed in cells of size `r` so that a
/// clearance query visits the `3^D` cells around a point.
pub(crate) struct SpatialHash<const D: usize> {
    radius: f64,
    cells: HashMap<[i64; D], Vec<usize>>,
    points: Vec<Point<D>>,
}

impl<const D: usize> SpatialHash<D> {
    pub(crate) fn new(radius: f64) -> Self {
        Self {
            radius,
            cells: HashMap::new(),
            points: Vec::new(),
        }
    }

    fn cell_of(&self, x: &Point<D>) -> [i64; D] {
        std::array::from_fn(|a| (x[a] / self.radius).floor() as i64)
    }

    /// `true` if no stored point lies strictly within `r` of `x`.
    pub(crate) fn is_clear(&self, x: &Point<D>) -> bool {
        self.within(x).is_none()
    }

    /// A stored point strictly within `r` of `x` (the first found), if any.
    pub(crate) fn within(&self, x: &Point<D>) -> Option<usize> {
        let centre = self.cell_of(x);
        let r2 = self.radius * self.radius;
        (0..3usize.pow(D as u32)).find_map(|offset| {
            let mut key = centre;
            let mut o = offset;
            for k in key.iter_mut() {
                *k += (o % 3) as i64 - 1;
                o /= 3;
            }
            self.cells.get(&key).and_then(|ids| {
                ids.iter()
                    .copied()
                    .find(|&j| (self.points[j] - x).norm_squared() < r2)
            })
        })
    }

    /// Stores `x` (without checking clearance).
    pub(crate) fn insert(&mut self, x: Point<D>) {
        let key = self.cell_of(&x);
        self.cells.entry(key).or_default().push(self.points.len());
        self.points.push(x);
    }

    /// Stored points, in insertion order.
    pub(crate) fn points(&self) -> &[Point<D>] {
        &self.points
    }

    /// Stored points, in insertion order.
    pub(crate) fn into_points(self) -> Vec<Point<D>> {
        self.points
    }
}
