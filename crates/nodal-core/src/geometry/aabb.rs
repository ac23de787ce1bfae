//! Axis-aligned bounding boxes.

use crate::Point;

/// The axis-aligned box `[min, max] = Π_k [min_k, max_k]`. Components may be `±∞` (half-spaces,
/// prisms); a box with some `max_k < min_k` is empty.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Aabb<const D: usize> {
    /// Lower corner.
    pub min: Point<D>,
    /// Upper corner.
    pub max: Point<D>,
}

impl<const D: usize> Aabb<D> {
    /// The box `[min, max]`, stored as given (no validation: an unordered box is empty).
    pub fn new(min: Point<D>, max: Point<D>) -> Self {
        Self { min, max }
    }

    /// The whole space `R^D` (all components `±∞`).
    pub fn everything() -> Self {
        Self::new(
            Point::from_element(f64::NEG_INFINITY),
            Point::from_element(f64::INFINITY),
        )
    }

    /// `true` if every component of both corners is finite.
    pub fn is_finite(&self) -> bool {
        self.min
            .iter()
            .chain(self.max.iter())
            .all(|v| v.is_finite())
    }

    /// `true` if some `max_k < min_k` or some component is NaN.
    pub fn is_empty(&self) -> bool {
        self.min
            .iter()
            .zip(self.max.iter())
            .any(|(lo, hi)| lo > hi || lo.is_nan() || hi.is_nan())
    }

    /// The extent `max − min`.
    pub fn extent(&self) -> Point<D> {
        self.max - self.min
    }

    /// The measure `Π_k (max_k − min_k)` (length, area, volume); `0` if empty.
    pub fn measure(&self) -> f64 {
        if self.is_empty() {
            0.0
        } else {
            self.extent().iter().product()
        }
    }

    /// `true` if `min_k ≤ x_k ≤ max_k` for every `k` (closed box).
    pub fn contains(&self, x: &Point<D>) -> bool {
        (0..D).all(|k| self.min[k] <= x[k] && x[k] <= self.max[k])
    }

    /// The smallest box containing both (`min = min(a, b)`, `max = max(a, b)` componentwise).
    /// An empty box is the neutral element.
    pub fn union(&self, o: &Self) -> Self {
        if self.is_empty() {
            return *o;
        }
        if o.is_empty() {
            return *self;
        }
        Self::new(self.min.inf(&o.min), self.max.sup(&o.max))
    }

    /// The common part (`min = max(a, b)`, `max = min(a, b)` componentwise); may be empty.
    pub fn intersection(&self, o: &Self) -> Self {
        Self::new(self.min.sup(&o.min), self.max.inf(&o.max))
    }

    /// The box grown by `margin` on every side: `[min − margin, max + margin]`.
    pub fn expanded(&self, margin: f64) -> Self {
        Self::new(self.min.add_scalar(-margin), self.max.add_scalar(margin))
    }

    /// The largest finite extent `max_k (max_k − min_k)` over finite components, or `0`.
    pub(crate) fn finite_diameter(&self) -> f64 {
        (0..D)
            .map(|k| self.max[k] - self.min[k])
            .filter(|e| e.is_finite())
            .fold(0.0, f64::max)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn b2(a: [f64; 2], b: [f64; 2]) -> Aabb<2> {
        Aabb::new(Point::from(a), Point::from(b))
    }

    #[test]
    fn measure_extent_contains() {
        let b = b2([0.0, -1.0], [2.0, 3.0]);
        assert_eq!(b.extent(), Point::from([2.0, 4.0]));
        assert_eq!(b.measure(), 8.0);
        assert!(b.contains(&Point::from([2.0, 0.0])));
        assert!(!b.contains(&Point::from([2.1, 0.0])));
        assert!(b.is_finite() && !b.is_empty());
    }

    #[test]
    fn empty_and_infinite() {
        let e = b2([1.0, 0.0], [0.0, 1.0]);
        assert!(e.is_empty());
        assert_eq!(e.measure(), 0.0);
        assert!(b2([f64::NAN, 0.0], [1.0, 1.0]).is_empty());
        let all = Aabb::<3>::everything();
        assert!(!all.is_finite() && !all.is_empty());
        assert!(all.contains(&Point::from([1e300, -1e300, 0.0])));
    }

    #[test]
    fn union_intersection_expanded() {
        let a = b2([0.0, 0.0], [2.0, 2.0]);
        let b = b2([1.0, -1.0], [3.0, 1.0]);
        assert_eq!(a.union(&b), b2([0.0, -1.0], [3.0, 2.0]));
        assert_eq!(a.intersection(&b), b2([1.0, 0.0], [2.0, 1.0]));
        assert!(a.intersection(&b2([5.0, 5.0], [6.0, 6.0])).is_empty());
        assert_eq!(a.union(&b2([1.0, 1.0], [0.0, 0.0])), a);
        assert_eq!(a.expanded(0.5), b2([-0.5, -0.5], [2.5, 2.5]));
    }
}
