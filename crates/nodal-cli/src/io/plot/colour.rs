//! The colour map of frame pictures: viridis (perceptually uniform, readable in grey and by
//! colour-blind readers) over a value range.

use plotters::style::RGBColor;

/// Viridis at ten evenly spaced stops (`viridis(10)` of R's viridisLite, matplotlib's map),
/// interpolated linearly between them.
const VIRIDIS: [(u8, u8, u8); 10] = [
    (0x44, 0x01, 0x54),
    (0x48, 0x28, 0x78),
    (0x3e, 0x4a, 0x89),
    (0x31, 0x68, 0x8e),
    (0x26, 0x82, 0x8e),
    (0x1f, 0x9e, 0x89),
    (0x35, 0xb7, 0x79),
    (0x6d, 0xcd, 0x59),
    (0xb4, 0xde, 0x2c),
    (0xfd, 0xe7, 0x25),
];

/// Viridis at `t` in `[0, 1]` (clamped).
pub fn viridis(t: f64) -> RGBColor {
    let x = t.clamp(0.0, 1.0) * (VIRIDIS.len() - 1) as f64;
    let k = (x.floor() as usize).min(VIRIDIS.len() - 2);
    let f = x - k as f64;
    let (a, b) = (VIRIDIS[k], VIRIDIS[k + 1]);
    let mix = |p: u8, q: u8| (f64::from(p) + f * (f64::from(q) - f64::from(p))).round() as u8;
    RGBColor(mix(a.0, b.0), mix(a.1, b.1), mix(a.2, b.2))
}

/// Colour of values that are not finite.
pub const MISSING: RGBColor = RGBColor(190, 190, 190);

/// A value range mapped onto viridis, low values dark blue, high values yellow.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ColourScale {
    /// Value at the dark end.
    pub lo: f64,
    /// Value at the bright end.
    pub hi: f64,
}

impl ColourScale {
    /// The range of the finite `values` (`0..1` without any); a constant field gets a range
    /// around its value so that the bar still has an extent.
    pub fn of(values: &[f64]) -> Self {
        let (lo, hi) = finite_range(values).unwrap_or((0.0, 1.0));
        if hi > lo {
            return Self { lo, hi };
        }
        let pad = if lo == 0.0 { 1.0 } else { 0.5 * lo.abs() };
        Self {
            lo: lo - pad,
            hi: hi + pad,
        }
    }

    /// The colour of `value` (values outside the range get the end colours).
    pub fn colour(&self, value: f64) -> RGBColor {
        if !value.is_finite() {
            return MISSING;
        }
        viridis((value - self.lo) / (self.hi - self.lo))
    }
}

/// Smallest and largest finite value, if any.
pub fn finite_range(values: &[f64]) -> Option<(f64, f64)> {
    values
        .iter()
        .copied()
        .filter(|v| v.is_finite())
        .fold(None, |r, v| match r {
            None => Some((v, v)),
            Some((lo, hi)) => Some((lo.min(v), hi.max(v))),
        })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ends_are_viridis_and_nan_is_grey() {
        let s = ColourScale::of(&[2.0, f64::NAN, -1.0, 5.0]);
        assert_eq!((s.lo, s.hi), (-1.0, 5.0));
        assert_eq!(s.colour(-1.0), RGBColor(68, 1, 84));
        assert_eq!(s.colour(5.0), RGBColor(253, 231, 37));
        assert_eq!(viridis(0.5), RGBColor(35, 144, 140));
        assert_eq!(s.colour(50.0), s.colour(5.0));
        assert_eq!(s.colour(f64::NAN), MISSING);
    }

    #[test]
    fn constant_and_empty_fields_get_a_range() {
        assert_eq!(ColourScale::of(&[]), ColourScale { lo: 0.0, hi: 1.0 });
        assert_eq!(
            ColourScale::of(&[0.0, 0.0]),
            ColourScale { lo: -1.0, hi: 1.0 }
        );
        assert_eq!(ColourScale::of(&[4.0]), ColourScale { lo: 2.0, hi: 6.0 });
        assert_eq!(finite_range(&[f64::INFINITY]), None);
    }
}
