//! [`Probe`]: the history of one particle, and the period of a signal from its zero crossings.

use nodal_core::Point;

/// One sample of a probe.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Sample<const D: usize> {
    /// `t`.
    pub time: f64,
    /// `u = x − X`.
    pub displacement: Point<D>,
    /// `v`.
    pub velocity: Point<D>,
}

/// The particle nearest to a named reference position, and its samples.
#[derive(Clone, Debug, PartialEq)]
pub struct Probe<const D: usize> {
    /// Its name.
    pub name: String,
    /// The particle (nearest in the reference configuration; the lowest index on ties).
    pub particle: usize,
    /// Samples in time order.
    pub samples: Vec<Sample<D>>,
}

impl<const D: usize> Probe<D> {
    /// The probe on the reference particle nearest to `position`.
    ///
    /// # Panics
    /// If `reference` is empty.
    pub fn nearest(name: &str, position: &Point<D>, reference: &[Point<D>]) -> Self {
        let particle = reference
            .iter()
            .enumerate()
            .map(|(i, x)| (i, (x - position).norm_squared()))
            .fold((usize::MAX, f64::INFINITY), |best, c| {
                if c.1 < best.1 {
                    c
                } else {
                    best
                }
            })
            .0;
        assert!(particle != usize::MAX, "a probe needs particles");
        Self {
            name: name.to_string(),
            particle,
            samples: Vec::new(),
        }
    }

    /// Appends a sample.
    pub fn record(&mut self, time: f64, displacement: Point<D>, velocity: Point<D>) {
        self.samples.push(Sample {
            time,
            displacement,
            velocity,
        });
    }
}

/// The period of `values(times)` from its zero crossings (linearly interpolated): the mean
/// spacing of successive upward crossings and that of successive downward ones, averaged when
/// both exist. A constant offset of the signal biases the two in opposite directions and
/// cancels in the average. `None` with fewer than two crossings of one direction.
pub fn period(times: &[f64], values: &[f64]) -> Option<f64> {
    let mut upward = Vec::new();
    let mut downward = Vec::new();
    for k in 1..times.len().min(values.len()) {
        let (a, b) = (values[k - 1], values[k]);
        let crossing = || times[k - 1] + (times[k] - times[k - 1]) * a / (a - b);
        if a < 0.0 && b >= 0.0 {
            upward.push(crossing());
        } else if a > 0.0 && b <= 0.0 {
            downward.push(crossing());
        }
    }
    let mean_spacing =
        |c: &[f64]| (c.len() >= 2).then(|| (c[c.len() - 1] - c[0]) / (c.len() - 1) as f64);
    match (mean_spacing(&upward), mean_spacing(&downward)) {
        (Some(u), Some(d)) => Some(0.5 * (u + d)),
        (u, d) => u.or(d),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn period_of_an_offset_sine() {
        let times: Vec<f64> = (0..20_000).map(|k| k as f64 * 1e-4).collect();
        let values: Vec<f64> = times
            .iter()
            .map(|t| (2.0 * std::f64::consts::PI * t / 0.254).sin() + 0.1)
            .collect();
        let p = period(&times, &values).unwrap();
        assert!((p - 0.254).abs() < 1e-6, "{p}");
        assert_eq!(period(&times[..100], &values[..100]), None);
    }

    #[test]
    fn nearest_particle() {
        let points = [Point::<2>::new(0.0, 0.0), Point::<2>::new(1.0, 0.0)];
        assert_eq!(
            Probe::nearest("p", &Point::<2>::new(0.7, 0.1), &points).particle,
            1
        );
    }
}
