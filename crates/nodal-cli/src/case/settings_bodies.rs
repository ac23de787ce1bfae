//! Validated `[[bodies]]`: the bodies of a dynamics case, each with its shape (a region of its
//! name), material and initial velocity, the keys a body omits falling back to `[dynamics]`'s;
//! and the material and initial-velocity keys that `[dynamics]` and the bodies share.

use nodal_core::expression::Expression;
use nodal_dynamics::{Hardening, InitialVelocity, Material, MaterialModel, J2};

use super::schema::{
    BodySpec, CaseFile, DynamicsSection, InitialVelocitySpec, MaterialName, ModeName,
    PlasticitySpec, Problem,
};
use super::settings_solve::positive;
use crate::error::InputError;

/// One validated `[[bodies]]` entry.
#[derive(Clone, Debug, PartialEq)]
pub struct BodySettings {
    /// `bodies[k].name`, also the name of the region of its particles.
    pub name: String,
    /// Its material.
    pub material: Material,
    /// `bodies[k].initial_velocity`; `None` keeps `[dynamics.initial_velocity]`.
    pub initial_velocity: Option<InitialVelocity>,
}

/// The material keys of a table: `material`, `young`, `poisson`, `density`, `plasticity`,
/// under `prefix`.
struct MaterialKeys<'a> {
    prefix: &'a str,
    /// What a missing key's error adds.
    hint: &'static str,
    model: Option<MaterialName>,
    young: Option<f64>,
    poisson: Option<f64>,
    density: Option<f64>,
    plasticity: Option<&'a PlasticitySpec>,
}

impl<'a> MaterialKeys<'a> {
    fn of_dynamics(s: &'a DynamicsSection, case: &CaseFile) -> Self {
        Self {
            prefix: "dynamics",
            hint: match (case.bodies.is_empty(), case.domain.is_some()) {
                (true, _) => "is required",
                (false, true) => {
                    "is required: the particles of [domain] outside every body take the \
                     material of [dynamics]"
                }
                (false, false) => "is required (or give every [[bodies]] entry its own)",
            },
            model: Some(s.material),
            young: s.young,
            poisson: s.poisson,
            density: s.density,
            plasticity: s.plasticity.as_ref(),
        }
    }

    fn of_body(body: &'a BodySpec, prefix: &'a str) -> Self {
        Self {
            prefix,
            hint: "is required: give it here or in [dynamics]",
            model: body.material,
            young: body.young,
            poisson: body.poisson,
            density: body.density,
            plasticity: body.plasticity.as_ref(),
        }
    }

    /// The material of these keys, each absent one taken from `fallback` (and named there
    /// when it is bad).
    fn material(&self, fallback: Option<&MaterialKeys<'_>>) -> Result<Material, InputError> {
        let pick = |name: &str, own: Option<f64>, other: Option<f64>| match (own, other) {
            (Some(v), _) => Ok((format!("{}.{name}", self.prefix), v)),
            (None, Some(v)) => Ok((format!("dynamics.{name}"), v)),
            (None, None) => Err(InputError::key(
                &format!("{}.{name}", self.prefix),
                self.hint,
            )),
        };
        let (young_key, young) = pick("young", self.young, fallback.and_then(|f| f.young))?;
        let young = positive(&young_key, young)?;
        let (poisson_key, poisson) =
            pick("poisson", self.poisson, fallback.and_then(|f| f.poisson))?;
        if !(poisson.is_finite() && poisson > -1.0 && poisson < 0.5) {
            return Err(InputError::key(
                &poisson_key,
                format!("must be in (-1, 0.5), got {poisson}"),
            ));
        }
        let (density_key, density) =
            pick("density", self.density, fallback.and_then(|f| f.density))?;
        let density = positive(&density_key, density)?;
        let model = match self
            .model
            .or(fallback.and_then(|f| f.model))
            .unwrap_or_default()
        {
            MaterialName::LinearElastic => MaterialModel::LinearElastic,
            MaterialName::SaintVenantKirchhoff => MaterialModel::SaintVenantKirchhoff,
            MaterialName::NeoHookean => MaterialModel::NeoHookean,
            MaterialName::Hencky => MaterialModel::Hencky,
        };
        let material = Material::from_young_poisson(model, young, poisson, density);
        // A table that names its own law does not take the plasticity of `[dynamics]`.
        let plasticity = match (self.plasticity, self.model, fallback) {
            (Some(own), _, _) => Some((self.prefix, own)),
            (None, None, Some(f)) => f.plasticity.map(|p| (f.prefix, p)),
            _ => None,
        };
        let Some((prefix, spec)) = plasticity else {
            return Ok(material);
        };
        let key = format!("{prefix}.plasticity");
        if model != MaterialModel::Hencky {
            return Err(InputError::key(
                &key,
                format!(
                    "needs material = \"hencky\" (J2 plasticity returns on the logarithmic \
                     elastic strain), not {:?}",
                    model.name()
                ),
            ));
        }
        Ok(material.with_plasticity(yield_law(spec, &key)?))
    }
}

/// The yield law of a `plasticity` table at `key`.
fn yield_law(spec: &PlasticitySpec, key: &str) -> Result<J2, InputError> {
    let yield_stress = positive(&format!("{key}.yield_stress"), spec.yield_stress)?;
    let modulus = spec.hardening_modulus;
    if !(modulus.is_finite() && modulus >= 0.0) {
        return Err(InputError::key(
            &format!("{key}.hardening_modulus"),
            format!("must be finite and at least 0, got {modulus}"),
        ));
    }
    let hardening = match (spec.saturation_stress, spec.saturation_exponent) {
        (None, None) => Hardening::Linear { modulus },
        (Some(saturation), Some(exponent)) => {
            if !(saturation.is_finite() && saturation >= yield_stress) {
                return Err(InputError::key(
                    &format!("{key}.saturation_stress"),
                    format!("must be at least yield_stress = {yield_stress}, got {saturation}"),
                ));
            }
            let exponent = positive(&format!("{key}.saturation_exponent"), exponent)?;
            Hardening::Saturation {
                modulus,
                saturation,
                exponent,
            }
        }
        (Some(_), None) | (None, Some(_)) => {
            return Err(InputError::key(
                key,
                "needs both saturation_stress and saturation_exponent, or neither",
            ))
        }
    };
    Ok(J2 {
        yield_stress,
        hardening,
    })
}

/// The material of `[dynamics]`, and the validated `[[bodies]]` of `case`. Without bodies, or
/// with bodies inside a `[domain]` (whose particles outside every body keep the material of
/// `[dynamics]`), `[dynamics]` must give `young`, `poisson` and `density`; with bodies whose
/// union is the domain, a key `[dynamics]` omits must be given by every body, and the material
/// of `[dynamics]` is then the first body's (every particle lies in a body).
pub fn materials(
    case: &CaseFile,
    s: &DynamicsSection,
    dimension: usize,
) -> Result<(Material, Vec<BodySettings>), InputError> {
    let own = MaterialKeys::of_dynamics(s, case);
    let bodies = case
        .bodies
        .iter()
        .enumerate()
        .map(|(k, body)| {
            let prefix = format!("bodies[{k}]");
            let material = MaterialKeys::of_body(body, &prefix).material(Some(&own))?;
            let velocity = body
                .initial_velocity
                .as_ref()
                .map(|v| {
                    initial_velocity(
                        v,
                        &format!("{prefix}.initial_velocity"),
                        &material,
                        dimension,
                    )
                })
                .transpose()?;
            Ok(BodySettings {
                name: body.name.clone(),
                material,
                initial_velocity: velocity,
            })
        })
        .collect::<Result<Vec<_>, InputError>>()?;
    let material = match bodies.first() {
        Some(first)
            if case.domain.is_none()
                && (s.young.is_none() || s.poisson.is_none() || s.density.is_none()) =>
        {
            first.material
        }
        _ => own.material(None)?,
    };
    Ok((material, bodies))
}

/// Checks `[[bodies]]` against the rest of the case: problem `"dynamics"` only, names of
/// letters, digits and `'_'` (they name output arrays and metrics), unique and distinct from
/// the `[regions]`.
pub fn check_bodies(case: &CaseFile) -> Result<(), InputError> {
    if case.bodies.is_empty() {
        return Ok(());
    }
    if case.case.problem != Problem::Dynamics {
        return Err(InputError::key(
            "bodies",
            format!(
                "are read by problem \"dynamics\" only, not {:?} (use [domain] and [regions])",
                case.case.problem.name()
            ),
        ));
    }
    for (k, body) in case.bodies.iter().enumerate() {
        let key = format!("bodies[{k}].name");
        let name = &body.name;
        if ["all", "other"].contains(&name.as_str()) {
            return Err(InputError::key(
                &key,
                format!("is {name:?}, a reserved name (\"all\" selects every particle in conditions, \"other\" names the particles of no body in the metrics)"),
            ));
        }
        if name.is_empty() || !name.chars().all(|c| c.is_ascii_alphanumeric() || c == '_') {
            return Err(InputError::key(
                &key,
                format!("is {name:?}: body names use only letters, digits and '_' (they name output arrays and metrics)"),
            ));
        }
        if case.bodies[..k].iter().any(|b| &b.name == name) {
            return Err(InputError::key(&key, format!("{name:?} names two bodies")));
        }
        if case.regions.contains_key(name) {
            return Err(InputError::key(
                &key,
                format!("{name:?} is also a [regions] name: a body is the region of its particles, so the names must differ"),
            ));
        }
    }
    Ok(())
}

/// The initial velocity of the table `v` at `key`, of a body of `material` (the cantilever
/// mode's `wave_fraction` is relative to its wave speed).
pub(super) fn initial_velocity(
    v: &InitialVelocitySpec,
    key: &str,
    material: &Material,
    dimension: usize,
) -> Result<InitialVelocity, InputError> {
    match (&v.value, v.mode) {
        (Some(_), Some(_)) => Err(InputError::key(
            key,
            "takes either value (expressions) or mode, not both",
        )),
        (None, None) => Err(InputError::key(
            key,
            "needs value (one expression of x, y, z per axis) or mode = \"cantilever_bending\"",
        )),
        (Some(values), None) => {
            if values.len() != dimension {
                return Err(InputError::key(
                    &format!("{key}.value"),
                    format!("has {} entries, expected {dimension}", values.len()),
                ));
            }
            let parsed = values
                .iter()
                .map(|e| {
                    let text = e.text();
                    Expression::parse(&text).map_err(|err| {
                        InputError::key(&format!("{key}.value"), format!("{text:?}: {err}"))
                    })
                })
                .collect::<Result<_, _>>()?;
            Ok(InitialVelocity::Field(parsed))
        }
        (None, Some(ModeName::CantileverBending)) => {
            let required = |name: &str, value: Option<f64>| {
                value.ok_or_else(|| {
                    InputError::key(
                        &format!("{key}.{name}"),
                        "is required by mode = \"cantilever_bending\"",
                    )
                })
            };
            let root = required("root", v.root)?;
            if !root.is_finite() {
                return Err(InputError::key(&format!("{key}.root"), "must be finite"));
            }
            let length = positive(&format!("{key}.length"), required("length", v.length)?)?;
            match (v.tip_velocity, v.wave_fraction) {
                (Some(tip_velocity), None) if tip_velocity.is_finite() => {
                    Ok(InitialVelocity::CantileverBending {
                        root,
                        length,
                        tip_velocity,
                    })
                }
                (None, Some(f)) if f.is_finite() => Ok(InitialVelocity::cantilever_wave_fraction(
                    root, length, f, material,
                )),
                (Some(_), Some(_)) => Err(InputError::key(
                    key,
                    "takes tip_velocity or wave_fraction, not both",
                )),
                _ => Err(InputError::key(
                    key,
                    "needs a finite tip_velocity, or wave_fraction (V_f, in units of c₀ = √(K/ρ₀))",
                )),
            }
        }
    }
}
