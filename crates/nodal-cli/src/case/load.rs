//! Reading a case file and applying `--set` overrides.

use std::path::{Path, PathBuf};

use super::schema::{CaseFile, ShapeSpec};
use crate::error::InputError;

/// A `--set key=value` override: `key` is a dotted path (`name[k]` in it picks entry `k` of an
/// array of tables, as in `bodies[1].young`), `value` is parsed as TOML, and taken as a plain
/// string when it does not parse (so `--set operators.kernel=cubic_spline` needs no inner
/// quotes).
#[derive(Clone, Debug, PartialEq)]
pub struct Override {
    /// Dotted key path, e.g. `cloud.spacing`.
    pub key: String,
    /// The new value.
    pub value: toml::Value,
}

impl std::str::FromStr for Override {
    type Err = InputError;

    fn from_str(s: &str) -> Result<Self, Self::Err> {
        let (key, raw) = s.split_once('=').ok_or_else(|| {
            InputError::new(format!(
                "--set {s:?}: expected KEY=VALUE, e.g. cloud.spacing=0.01"
            ))
        })?;
        let key = key.trim();
        if key.is_empty() || key.split('.').any(|part| part.trim().is_empty()) {
            return Err(InputError::new(format!(
                "--set {s:?}: the key must be a dotted path such as cloud.spacing"
            )));
        }
        let raw = raw.trim();
        let value = toml::from_str::<toml::Table>(&format!("v = {raw}"))
            .ok()
            .and_then(|mut t| t.remove("v"))
            .unwrap_or_else(|| toml::Value::String(raw.to_string()));
        Ok(Self {
            key: key.to_string(),
            value,
        })
    }
}

/// Sets `table[key] = value` along a dotted path, creating missing tables.
pub fn apply_override(table: &mut toml::Table, o: &Override) -> Result<(), InputError> {
    let parts: Vec<&str> = o.key.split('.').map(str::trim).collect();
    let (last, parents) = parts.split_last().expect("validated non-empty key");
    let mut current = table;
    for (depth, part) in parents.iter().enumerate() {
        let entry = match indexed(part) {
            // `name[k]`: entry k of an array of tables, such as `bodies[1]`.
            Some((name, k)) => {
                let entries = match current.get_mut(name) {
                    Some(toml::Value::Array(entries)) => entries,
                    _ => {
                        return Err(InputError::key(
                            &o.key,
                            format!("cannot set it: the case has no [[{name}]] entries"),
                        ))
                    }
                };
                let count = entries.len();
                entries.get_mut(k).ok_or_else(|| {
                    InputError::key(
                        &o.key,
                        format!(
                            "cannot set it: the case has {count} [[{name}]] entries, numbered from 0"
                        ),
                    )
                })?
            }
            None => current
                .entry(part.to_string())
                .or_insert_with(|| toml::Value::Table(toml::Table::new())),
        };
        current = match entry {
            toml::Value::Table(t) => t,
            other => {
                return Err(InputError::key(
                    &o.key,
                    format!(
                        "cannot set it: {} is a {}, not a table",
                        parts[..=depth].join("."),
                        other.type_str()
                    ),
                ))
            }
        };
    }
    current.insert(last.to_string(), o.value.clone());
    Ok(())
}

/// `("name", k)` of a key part `name[k]`.
fn indexed(part: &str) -> Option<(&str, usize)> {
    let (name, rest) = part.split_once('[')?;
    let k = rest.strip_suffix(']')?.parse().ok()?;
    Some((name, k))
}

/// Reads `path`, applies the overrides in order, and deserialises the result.
///
/// Without overrides, errors carry the file's line and column; with overrides they name the key
/// path (the text no longer matches the file).
pub fn load_case(path: &Path, overrides: &[Override]) -> Result<CaseFile, InputError> {
    let text = std::fs::read_to_string(path)
        .map_err(|e| InputError::file(path, format!("cannot read the case file: {e}")))?;
    let case = parse_case(&text, overrides).map_err(|message| InputError::file(path, message))?;
    Ok(anchored(case, path))
}

/// `case` with its files (`cloud.file`, the `file` of mesh and polygon shapes), relative to the
/// case file at `path`, made absolute: the case then names the same files wherever it is
/// written (`case.resolved.toml` in the output folder, which a restart reads).
fn anchored(mut case: CaseFile, path: &Path) -> CaseFile {
    let dir = path.parent().unwrap_or(Path::new("."));
    if let Some(file) = &mut case.cloud.file {
        anchor(file, dir);
    }
    let bodies = case.bodies.iter_mut().map(|b| &mut b.shape);
    for shape in case
        .domain
        .iter_mut()
        .chain(case.regions.values_mut())
        .chain(bodies)
    {
        anchor_shape(shape, dir);
    }
    case
}

/// `file` joined to `dir` (when relative) and made absolute.
fn anchor(file: &mut PathBuf, dir: &Path) {
    let joined = dir.join(&*file);
    *file = std::path::absolute(&joined).unwrap_or(joined);
}

/// Every `file` of the shape tree `shape` anchored at `dir`.
fn anchor_shape(shape: &mut ShapeSpec, dir: &Path) {
    match shape {
        ShapeSpec::Mesh { file, .. }
        | ShapeSpec::Polygon {
            file: Some(file), ..
        } => anchor(file, dir),
        ShapeSpec::Union { parts } | ShapeSpec::Intersection { parts } => {
            parts.iter_mut().for_each(|p| anchor_shape(p, dir))
        }
        ShapeSpec::Difference { base, minus } => {
            anchor_shape(base, dir);
            minus.iter_mut().for_each(|p| anchor_shape(p, dir));
        }
        ShapeSpec::Box { .. }
        | ShapeSpec::Ball { .. }
        | ShapeSpec::HalfSpace { .. }
        | ShapeSpec::Cylinder { .. }
        | ShapeSpec::Polygon { file: None, .. } => {}
    }
}

/// One run of a parameter study: `path` with `overrides`, without its `[study]`, and with
/// `set` (the study's key at one of its values) applied last.
pub fn load_study_run(
    path: &Path,
    overrides: &[Override],
    set: &Override,
) -> Result<CaseFile, InputError> {
    let text = std::fs::read_to_string(path)
        .map_err(|e| InputError::file(path, format!("cannot read the case file: {e}")))?;
    let mut table: toml::Table = toml::from_str(&text).map_err(|e| InputError::file(path, e))?;
    for o in overrides {
        apply_override(&mut table, o)?;
    }
    table.remove("study");
    apply_override(&mut table, set)?;
    let case = from_table(table).map_err(|message| InputError::file(path, message))?;
    Ok(anchored(case, path))
}

/// The case of an override-edited `table`; the error names the key path.
fn from_table(table: toml::Table) -> Result<CaseFile, String> {
    serde_path_to_error::deserialize::<_, CaseFile>(toml::Value::Table(table)).map_err(|e| {
        let path = e.path().to_string();
        let inner = e.into_inner().to_string();
        let message: Vec<&str> = inner
            .lines()
            .filter(|l| !l.starts_with("in `") && !l.trim().is_empty())
            .collect();
        format!("after --set overrides, key {path}: {}", message.join(" "))
    })
}

/// [`load_case`] on a string; the error is a message without the file name.
pub fn parse_case(text: &str, overrides: &[Override]) -> Result<CaseFile, String> {
    if overrides.is_empty() {
        return toml::from_str::<CaseFile>(text).map_err(|e| e.to_string().trim_end().to_string());
    }
    let mut table: toml::Table = toml::from_str(text).map_err(|e| e.to_string())?;
    for o in overrides {
        apply_override(&mut table, o).map_err(|e| e.message)?;
    }
    from_table(table)
}

#[cfg(test)]
mod tests {
    use super::*;

    const MINIMAL: &str = r#"
[case]
name = "t"
problem = "cloud"
dimension = 2
[domain]
shape = "box"
min = [0.0, 0.0]
max = [1.0, 1.0]
[cloud]
spacing = 0.1
"#;

    #[test]
    fn override_values_parse_as_toml_or_string() {
        let o: Override = "cloud.spacing=0.01".parse().unwrap();
        assert_eq!(o.value, toml::Value::Float(0.01));
        let o: Override = "operators.kernel=cubic_spline".parse().unwrap();
        assert_eq!(o.value, toml::Value::String("cubic_spline".into()));
        let o: Override = r#"operators.kernel="cubic_spline""#.parse().unwrap();
        assert_eq!(o.value, toml::Value::String("cubic_spline".into()));
        let o: Override = "study.spacings=[0.1, 0.05]".parse().unwrap();
        assert!(matches!(o.value, toml::Value::Array(ref a) if a.len() == 2));
        assert!("nokey".parse::<Override>().is_err());
        assert!("a..b=1".parse::<Override>().is_err());
    }

    #[test]
    fn overrides_reach_the_case() {
        let o = [
            "cloud.spacing=0.05".parse().unwrap(),
            "study.spacings=[0.1,0.05]".parse().unwrap(),
        ];
        let case = parse_case(MINIMAL, &o).unwrap();
        assert_eq!(case.cloud.spacing, 0.05);
        assert_eq!(case.study.unwrap().spacings, Some(vec![0.1, 0.05]));
    }

    #[test]
    fn an_override_reaches_an_entry_of_an_array_of_tables() {
        let text = format!(
            "{MINIMAL}\n[[bodies]]\nname = \"a\"\nshape = {{ shape = \"disk\", centre = [0, 0], radius = 1 }}\n\n[[bodies]]\nname = \"b\"\nshape = {{ shape = \"disk\", centre = [3, 0], radius = 1 }}\n"
        );
        let o = ["bodies[1].young=5.0".parse().unwrap()];
        let case = parse_case(&text, &o).unwrap();
        assert_eq!(case.bodies[1].young, Some(5.0));
        assert_eq!(case.bodies[0].young, None);
        let past = ["bodies[2].young=5.0".parse().unwrap()];
        let e = parse_case(&text, &past).unwrap_err();
        assert!(e.contains("has 2 [[bodies]] entries"), "{e}");
        let none = ["probes[0].name=\"p\"".parse().unwrap()];
        let e = parse_case(&text, &none).unwrap_err();
        assert!(e.contains("no [[probes]] entries"), "{e}");
    }

    #[test]
    fn unknown_keys_name_the_key_and_position() {
        let bad = MINIMAL.replace("spacing = 0.1", "spacing = 0.1\nspasing = 2");
        let e = parse_case(&bad, &[]).unwrap_err();
        assert!(e.contains("spasing") && e.contains("line"), "{e}");
        let e = parse_case(MINIMAL, &["cloud.spasing=1".parse().unwrap()]).unwrap_err();
        assert!(e.contains("spasing") && e.contains("cloud"), "{e}");
    }

    #[test]
    fn wrong_types_are_reported() {
        let e = parse_case(MINIMAL, &["cloud.spacing=\"a\"".parse().unwrap()]).unwrap_err();
        assert!(e.contains("cloud.spacing"), "{e}");
        let e =
            parse_case(&MINIMAL.replace("dimension = 2", "dimension = \"2\""), &[]).unwrap_err();
        assert!(e.contains("dimension"), "{e}");
        let e = parse_case(MINIMAL, &["case.name.x=1".parse().unwrap()]).unwrap_err();
        assert!(e.contains("case.name"), "{e}");
    }
}
