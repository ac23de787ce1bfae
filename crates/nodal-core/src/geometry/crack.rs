//! [`Crack`]: a straight slit in a 2D domain, traction-free on both faces.

use crate::Point;

/// A straight crack from `start` to `end` in 2D: a slit of zero width in `Ω`.
///
/// The domain's signed distance does not see it; the discretisation does, twice: pairs whose
/// segment crosses the crack are not neighbours (the visibility criterion, see
/// [`remove_hidden_pairs`](crate::neighbours::remove_hidden_pairs)), and the Voronoi cells cut
/// by the crack keep the side of their node, the crack faces adding `∫ n dS` to the boundary
/// terms (see [`voronoi_cells_2d_cracked`](crate::volume::voronoi_cells_2d_cracked)).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Crack {
    /// One end.
    pub start: Point<2>,
    /// The other end.
    pub end: Point<2>,
}

/// 2D orientation `(b − a) × (c − a)`: positive when `a, b, c` turn counter-clockwise.
fn orient(a: &Point<2>, b: &Point<2>, c: &Point<2>) -> f64 {
    let (u, v) = (b - a, c - a);
    u[0] * v[1] - u[1] * v[0]
}

impl Crack {
    /// The crack from `start` to `end`.
    pub fn new(start: Point<2>, end: Point<2>) -> Self {
        Self { start, end }
    }

    /// `|end − start|`.
    pub fn length(&self) -> f64 {
        (self.end - self.start).norm()
    }

    /// Whether the segment `[p, q]` properly crosses the crack: the end points of each segment
    /// lie strictly on opposite sides of the other's line,
    /// `o(s, e, p) o(s, e, q) < 0` and `o(p, q, s) o(p, q, e) < 0` with `o` the orientation.
    /// Touching an end or a face (a zero orientation) is not a crossing, so a segment through a
    /// crack tip stays visible.
    pub fn crosses(&self, p: &Point<2>, q: &Point<2>) -> bool {
        let (s, e) = (&self.start, &self.end);
        orient(s, e, p) * orient(s, e, q) < 0.0 && orient(p, q, s) * orient(p, q, e) < 0.0
    }

    /// Signed side of `x`: `(e − s) × (x − s) / |e − s|`, the distance to the crack line,
    /// positive on the left of the direction `start → end`.
    pub fn side(&self, x: &Point<2>) -> f64 {
        orient(&self.start, &self.end, x) / self.length()
    }

    /// The unit normal of the crack line on its left, `R(e − s)/|e − s|` with `R(t) = (−t_y, t_x)`.
    pub fn left_normal(&self) -> Point<2> {
        let t = (self.end - self.start) / self.length();
        Point::from([-t[1], t[0]])
    }

    /// Whether the segment is degenerate or not finite (not a usable crack).
    pub fn is_degenerate(&self) -> bool {
        let finite = self
            .start
            .iter()
            .chain(self.end.iter())
            .all(|c| c.is_finite());
        !finite || self.length() == 0.0
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn p(x: f64, y: f64) -> Point<2> {
        Point::from([x, y])
    }

    #[test]
    fn crossing_is_proper() {
        let c = Crack::new(p(-1.0, 0.0), p(1.0, 0.0));
        assert!(c.crosses(&p(0.0, -1.0), &p(0.2, 1.0)));
        assert!(!c.crosses(&p(0.0, 0.5), &p(0.2, 1.0)));
        // Beyond the tip, and through the tip exactly.
        assert!(!c.crosses(&p(1.5, -1.0), &p(1.5, 1.0)));
        assert!(!c.crosses(&p(1.0, -1.0), &p(1.0, 1.0)));
        // Touching a face.
        assert!(!c.crosses(&p(0.0, 0.0), &p(0.0, 1.0)));
        assert!(c.side(&p(0.3, 0.25)) > 0.0);
        assert!((c.left_normal() - p(0.0, 1.0)).norm() < 1e-15);
    }
}
