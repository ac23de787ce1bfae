//! The guard of every output: no number that is not finite reaches a frame or `summary.json`.

use super::summary::Metrics;
use super::vtk::{Field, Values};

/// The first value that is not finite among `fields` (node-major) and `metrics`, said as
/// "field `u` is NaN at node 17" or "metric `error_max_rel` is inf"; `None` if all are finite.
pub fn first_non_finite(fields: &[Field], metrics: &Metrics) -> Option<String> {
    for field in fields {
        let Values::F64(values) = &field.values else {
            continue;
        };
        if let Some(k) = values.iter().position(|v| !v.is_finite()) {
            let node = k / field.components.max(1) as usize;
            return Some(format!(
                "field `{}` is {} at node {node}",
                field.name, values[k]
            ));
        }
    }
    metrics
        .iter()
        .find(|(_, v)| !v.is_finite())
        .map(|(name, v)| format!("metric `{name}` is {v}"))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_the_first_non_finite_value() {
        let mut metrics = Metrics::new();
        metrics.insert("a".into(), 1.0);
        let fine = vec![Field::scalar("u", vec![0.0, 1.0])];
        assert_eq!(first_non_finite(&fine, &metrics), None);
        let vector = Field {
            name: "v".into(),
            components: 3,
            values: Values::F64(vec![0.0, 0.0, 0.0, 1.0, f64::NAN, 0.0]),
        };
        assert_eq!(
            first_non_finite(&[vector], &metrics).as_deref(),
            Some("field `v` is NaN at node 1")
        );
        metrics.insert("b".into(), f64::INFINITY);
        assert_eq!(
            first_non_finite(&fine, &metrics).as_deref(),
            Some("metric `b` is inf")
        );
    }
}
