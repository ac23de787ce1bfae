//! Validated, dimension-independent settings of a case: every scalar key checked, with an error
//! that names the key and the value.

use std::path::{Path, PathBuf};

use nodal_core::cloud::{BoundaryMode, CloudError, CloudSpec, Layout};
use nodal_core::discretise::{DiscretisationSpec, SpecConflict};
use nodal_core::expression::Expression;
use nodal_core::geometry::Crack;
use nodal_core::kernel::KernelKind;
use nodal_core::neighbours::SearchMethod;
use nodal_core::operator::GradientKind;
use nodal_core::volume::IntegrationGrid;

use super::schema::{
    BoundaryName, CaseFile, CloudSection, CorrectionName, EmbeddedBoundaryName, GradientName,
    KernelName, LayoutName, Problem, SearchName, VolumesName,
};
use super::settings_bodies::check_bodies;
use super::settings_dynamics::DynamicsSettings;
use super::settings_solve::{
    diffusion_settings, elasticity_settings, DiffusionSettings, ElasticitySettings, StaticSettings,
};
use crate::error::InputError;

/// Largest accepted support ratio `H/h`: beyond it stencils hold hundreds of nodes in 2D and
/// thousands in 3D, which no method of this code needs.
pub const MAX_SUPPORT_RATIO: f64 = 8.0;

/// Where the nodes come from.
#[derive(Clone, Debug, PartialEq)]
pub enum CloudSource {
    /// Generated in `[domain]`.
    Generate {
        /// Layout and boundary mode (the spacing is per run).
        layout: Layout,
        /// Boundary mode.
        boundary: BoundaryMode,
        /// `cloud.grading`.
        grading: Option<Expression>,
    },
    /// Read from a CSV or VTK file (path resolved against the case file's folder).
    File(PathBuf),
}

/// Validated `[operators]` keys of problem `"operators"`.
#[derive(Clone, Debug, PartialEq)]
pub struct OperatorSettings {
    /// `operators.gradient`.
    pub gradient: GradientKind,
    /// `operators.volumes`.
    pub volumes: VolumesName,
    /// `operators.correction`.
    pub correction: CorrectionName,
    /// `operators.correction_tolerance`.
    pub tolerance: f64,
    /// `operators.voronoi_samples`.
    pub voronoi_samples: usize,
    /// `operators.integration_cells`, `operators.integration_order`.
    pub integration: IntegrationGrid,
    /// `operators.embedded_boundary`.
    pub embedded_boundary: EmbeddedBoundaryName,
    /// `[[cracks]]`.
    pub cracks: Vec<Crack>,
}

/// The problem of a case with its validated keys: each problem holds exactly what it needs.
#[derive(Clone, Debug, PartialEq)]
pub enum ProblemSettings {
    /// `"cloud"`: the point cloud and its neighbours.
    Cloud,
    /// `"operators"`: the operators and their consistency and compatibility errors.
    Operators,
    /// `"diffusion"`: `[diffusion]`, conditions and solver.
    Diffusion(DiffusionSettings, StaticSettings),
    /// `"elasticity"`: `[elasticity]`, conditions and solver.
    Elasticity(ElasticitySettings, StaticSettings),
    /// `"dynamics"`: `[dynamics]`, conditions and probes.
    Dynamics(Box<DynamicsSettings>),
}

impl ProblemSettings {
    /// Validates the keys of the problem `case.problem` names (dimension `dimension`, operators
    /// `gradient`).
    fn from_case(
        case: &CaseFile,
        dimension: usize,
        gradient: GradientKind,
    ) -> Result<Self, InputError> {
        let problem = case.case.problem;
        if problem != Problem::Dynamics && !case.walls.is_empty() {
            return Err(InputError::key(
                "walls",
                "only problem \"dynamics\" has walls",
            ));
        }
        check_bodies(case)?;
        if problem != Problem::Dynamics && !case.probes.is_empty() {
            return Err(InputError::key(
                "probes",
                "only problem \"dynamics\" has probes",
            ));
        }
        Ok(match problem {
            Problem::Cloud => Self::Cloud,
            Problem::Operators => Self::Operators,
            Problem::Diffusion => {
                let diffusion = diffusion_settings(case)?;
                let has_exact = diffusion.exact.is_some();
                Self::Diffusion(
                    diffusion,
                    StaticSettings::from_case(case, problem, dimension, has_exact)?,
                )
            }
            Problem::Elasticity => {
                let elasticity = elasticity_settings(case, dimension)?;
                let has_exact = elasticity.exact.is_some();
                Self::Elasticity(
                    elasticity,
                    StaticSettings::from_case(case, problem, dimension, has_exact)?,
                )
            }
            Problem::Dynamics => Self::Dynamics(Box::new(DynamicsSettings::from_case(
                case, dimension, gradient,
            )?)),
        })
    }

    /// The problem's name, as `case.problem` spells it.
    pub fn name(&self) -> &'static str {
        self.kind().name()
    }

    /// Which problem this is.
    pub fn kind(&self) -> Problem {
        match self {
            Self::Cloud => Problem::Cloud,
            Self::Operators => Problem::Operators,
            Self::Diffusion(..) => Problem::Diffusion,
            Self::Elasticity(..) => Problem::Elasticity,
            Self::Dynamics(_) => Problem::Dynamics,
        }
    }
}

/// Everything about a case that does not depend on the dimension.
#[derive(Clone, Debug, PartialEq)]
pub struct Settings {
    /// `case.name`.
    pub name: String,
    /// `case.problem` and its keys.
    pub problem: ProblemSettings,
    /// `case.dimension`.
    pub dimension: usize,
    /// Node source.
    pub source: CloudSource,
    /// One spacing per run: `study.spacings`, or `[cloud.spacing]`.
    pub spacings: Vec<f64>,
    /// `true` when `[study]` is present.
    pub is_study: bool,
    /// `operators.kernel`.
    pub kernel: KernelKind,
    /// `operators.support`.
    pub support_ratio: f64,
    /// `neighbours.search`.
    pub search: SearchMethod,
    /// `[operators]` keys of problem `"operators"`.
    pub operators: OperatorSettings,
    /// `[adapt]`: the uniform-pressure flow run on every cloud before the problem.
    pub adapt: Option<nodal_core::adapt::AdaptSpec>,
    /// Output directory.
    pub output: PathBuf,
    /// Warnings about keys that have no effect.
    pub warnings: Vec<String>,
    /// The most memory a direct factor (the exact correction's, a static solver's) may take: not
    /// a case key but set by the run ([`crate::run::memory::factor_limit`]); `None`: no limit.
    pub factor_memory: Option<u64>,
}

impl Settings {
    /// Validates the scalar keys of `case`, read from `case_path`.
    pub fn from_case(case: &CaseFile, case_path: &Path) -> Result<Self, InputError> {
        let name = case_name(case)?;
        let dimension = match case.case.dimension {
            2 => 2,
            3 => 3,
            d => {
                return Err(InputError::key(
                    "case.dimension",
                    format!("must be 2 or 3, got {d}"),
                ))
            }
        };
        let mut warnings = Vec::new();
        let source = cloud_source(case, case_path, &mut warnings)?;
        let (spacings, is_study) = spacings(case, &source)?;
        let (kernel, support_ratio) = kernel_and_support(case)?;
        let search = match case.neighbours.search {
            SearchName::CellList => SearchMethod::CellList,
            SearchName::KdTree => SearchMethod::KdTree,
            SearchName::BruteForce => SearchMethod::BruteForce,
        };
        let operators = operator_settings(case)?;
        let problem = ProblemSettings::from_case(case, dimension, operators.gradient)?;
        let adapt = super::settings_adapt::adapt_settings(case)?;
        if matches!(problem, ProblemSettings::Dynamics(_)) && is_study {
            return Err(InputError::key(
                "study",
                "is not available for problem \"dynamics\" (one run per case)",
            ));
        }
        let output = case
            .output
            .directory
            .clone()
            .unwrap_or_else(|| PathBuf::from("out").join(&name));
        Ok(Self {
            name,
            problem,
            dimension,
            source,
            spacings,
            is_study,
            kernel,
            support_ratio,
            search,
            operators,
            adapt,
            output,
            warnings,
            factor_memory: None,
        })
    }

    /// The discretisation of the case's operators, with its search and factor limit.
    pub fn discretisation_spec(&self) -> DiscretisationSpec {
        DiscretisationSpec {
            factor_memory: self.factor_memory,
            ..self.operators.spec(self.search)
        }
    }

    /// The cloud spec of run `spacing`, for generated clouds.
    pub fn cloud_spec(&self, spacing: f64) -> Option<CloudSpec> {
        match &self.source {
            CloudSource::Generate {
                layout,
                boundary,
                grading,
            } => Some(CloudSpec {
                spacing,
                layout: *layout,
                boundary: *boundary,
                grading: grading.clone(),
            }),
            CloudSource::File(_) => None,
        }
    }
}

/// `case.name`, trimmed: it names files, so letters, digits, `-`, `_` and `.` only.
fn case_name(case: &CaseFile) -> Result<String, InputError> {
    let name = case.case.name.trim().to_string();
    if name.is_empty()
        || !name
            .chars()
            .all(|c| c.is_ascii_alphanumeric() || "-_.".contains(c))
    {
        return Err(InputError::key(
        "case.name",
        format!("{:?} must be non-empty and use only letters, digits, '-', '_' and '.' (it names files)", case.case.name),
        ));
    }
    Ok(name)
}

/// Where the nodes come from (`cloud.layout`, `cloud.file`, `[domain]`); warns in `warnings`
/// about keys the layout ignores.
fn cloud_source(
    case: &CaseFile,
    case_path: &Path,
    warnings: &mut Vec<String>,
) -> Result<CloudSource, InputError> {
    let cloud = &case.cloud;
    let seed = cloud.seed;
    let layout = match cloud.layout {
        LayoutName::Lattice => Layout::Lattice,
        LayoutName::Jittered => Layout::Jittered {
            jitter: cloud.jitter.unwrap_or(0.25),
            seed,
        },
        LayoutName::PoissonDisk => Layout::PoissonDisk { seed },
        LayoutName::File => Layout::Lattice,
    };
    if cloud.jitter.is_some() && cloud.layout != LayoutName::Jittered {
        warnings.push("cloud.jitter has no effect unless cloud.layout = \"jittered\"".into());
    }
    let boundary = match cloud.boundary {
        BoundaryName::Embedded => BoundaryMode::Embedded,
        BoundaryName::Fitted => BoundaryMode::Fitted,
    };
    let source = match (cloud.layout, &cloud.file) {
        (LayoutName::File, Some(file)) => {
            let base = case_path.parent().unwrap_or(Path::new("."));
            CloudSource::File(base.join(file))
        }
        (LayoutName::File, None) => {
            return Err(InputError::key(
                "cloud.file",
                "is required with cloud.layout = \"file\" (a .csv, .vtk, .vtu or .vtp file)",
            ))
        }
        (_, file) => {
            if file.is_some() {
                warnings.push("cloud.file has no effect unless cloud.layout = \"file\"".into());
            }
            if case.domain.is_none() && case.bodies.is_empty() {
                return Err(InputError::key(
                    "domain",
                    "is required to generate a cloud (or set cloud.layout = \"file\", or give [[bodies]])",
                ));
            }
            CloudSource::Generate {
                layout,
                boundary,
                grading: grading(cloud)?,
            }
        }
    };
    if case.case.problem != Problem::Cloud
        && cloud.boundary == BoundaryName::Embedded
        && cloud.layout == LayoutName::PoissonDisk
        && case.operators.embedded_boundary == EmbeddedBoundaryName::Points
    {
        return Err(InputError::key(
                "operators.embedded_boundary",
                "\"points\" pairs inside nodes with removed lattice sites, which a Poisson-disk cloud has not; use \"nodes\" or a lattice layout",
            ));
    }
    if case.case.problem != Problem::Cloud && case.domain.is_none() && case.bodies.is_empty() {
        return Err(InputError::key(
            "domain",
            format!(
                "is required by problem {:?} (cells and boundary terms are clipped by it)",
                case.case.problem.name()
            ),
        ));
    }
    Ok(source)
}

/// One spacing per run, checked against the cloud spec, and whether `[study]` asks for several.
fn spacings(case: &CaseFile, source: &CloudSource) -> Result<(Vec<f64>, bool), InputError> {
    let cloud = &case.cloud;
    if !(cloud.spacing.is_finite() && cloud.spacing > 0.0) {
        return Err(InputError::key(
            "cloud.spacing",
            format!("must be positive and finite, got {}", cloud.spacing),
        ));
    }
    let (spacings, is_study) = match case.study.as_ref().and_then(|s| s.spacings.as_ref()) {
        Some(spacings) => {
            if spacings.is_empty() {
                return Err(InputError::key(
                    "study.spacings",
                    "is empty; list at least one spacing",
                ));
            }
            (spacings.clone(), true)
        }
        None => (vec![cloud.spacing], false),
    };
    let spacing_key = if is_study {
        "study.spacings"
    } else {
        "cloud.spacing"
    };
    for &h in &spacings {
        if !(h.is_finite() && h > 0.0) {
            return Err(InputError::key(
                spacing_key,
                format!("must be positive, got {h}"),
            ));
        }
    }
    if let CloudSource::Generate {
        layout,
        boundary,
        grading,
    } = source
    {
        for &spacing in &spacings {
            CloudSpec {
                spacing,
                layout: *layout,
                boundary: *boundary,
                grading: grading.clone(),
            }
            .validate()
            .map_err(cloud_error)?;
        }
    }
    Ok((spacings, is_study))
}

/// `operators.kernel` and `operators.support`, the support radius over the spacing, in range
/// for the kernel.
fn kernel_and_support(case: &CaseFile) -> Result<(KernelKind, f64), InputError> {
    let kernel = kernel_kind(case.operators.kernel);
    let support_ratio = case.operators.support;
    let min_ratio = kernel.min_support_ratio();
    if !(support_ratio.is_finite() && (min_ratio..=MAX_SUPPORT_RATIO).contains(&support_ratio)) {
        return Err(InputError::key(
                "operators.support",
                format!(
                    "{support_ratio} is outside [{min_ratio}, {MAX_SUPPORT_RATIO}] for kernel {:?} (support radius over spacing)",
                    kernel.name()
                ),
            ));
    }
    Ok((kernel, support_ratio))
}

/// `cloud.grading`, parsed: an expression of `x, y, z` (not `t`: a cloud does not move).
fn grading(cloud: &CloudSection) -> Result<Option<Expression>, InputError> {
    let Some(text) = &cloud.grading else {
        return Ok(None);
    };
    let key = "cloud.grading";
    let g = Expression::parse(text).map_err(|e| InputError::key(key, format!("{text:?}: {e}")))?;
    if g.uses("t") {
        return Err(InputError::key(
            key,
            format!("{text:?} uses t; the relative spacing is a function of x, y, z only"),
        ));
    }
    Ok(Some(g))
}

fn operator_settings(case: &CaseFile) -> Result<OperatorSettings, InputError> {
    let o = &case.operators;
    let updated_lagrangian = case
        .dynamics
        .as_ref()
        .is_some_and(|d| d.formulation == super::schema::FormulationName::UpdatedLagrangian);
    let correction = o.correction.unwrap_or(match case.case.problem {
        Problem::Cloud | Problem::Operators => CorrectionName::None,
        // Compatible by construction.
        _ if o.gradient == GradientName::Volume => CorrectionName::None,
        // Its operators are rebuilt on the current positions; the reference ones only give
        // volumes and boundary terms.
        Problem::Dynamics if updated_lagrangian => CorrectionName::None,
        _ => CorrectionName::Exact,
    });
    if updated_lagrangian && case.case.problem == Problem::Dynamics {
        if let Some(c) = o.correction.filter(|c| *c != CorrectionName::None) {
            return Err(InputError::key(
                "operators.correction",
                format!(
                    "\"{}\": the updated-Lagrangian formulation rebuilds its gradient on the current positions and uses the reference operators for volumes and boundary terms only; remove the key or set \"none\"",
                    if c == CorrectionName::Exact { "exact" } else { "approximate" }
                ),
            ));
        }
    }
    let updated_reference = case
        .dynamics
        .as_ref()
        .is_some_and(|d| d.formulation == super::schema::FormulationName::UpdatedReference);
    if updated_reference && correction == CorrectionName::None {
        return Err(InputError::key(
            "operators.correction",
            "\"none\": the updated-reference formulation corrects the operators of every new reference to compatibility with the boundary vectors of the first one, which must be compatible; remove the key or set \"exact\"",
        ));
    }
    let gradient = match o.gradient {
        GradientName::Sph => GradientKind::Sph,
        GradientName::Rsph0 => GradientKind::Rsph0,
        GradientName::Rsph1 => GradientKind::Rsph1,
        GradientName::Mls => GradientKind::Mls,
        GradientName::Mls2 => GradientKind::Mls2,
        GradientName::Volume => GradientKind::Volume,
    };
    if updated_reference
        && case.case.problem == Problem::Dynamics
        && gradient != GradientKind::Rsph1
    {
        return Err(InputError::key(
            "operators.gradient",
            format!(
                "{:?}: the updated-reference formulation rebuilds corrected RSPH1 at every update; remove the key or set \"rsph1\" (\"mls2\" for thin bodies runs in the total Lagrangian)",
                gradient.name()
            ),
        ));
    }
    if !(o.correction_tolerance.is_finite() && o.correction_tolerance > 0.0) {
        return Err(InputError::key(
            "operators.correction_tolerance",
            format!("must be positive, got {}", o.correction_tolerance),
        ));
    }
    let voronoi_samples = bounded("operators.voronoi_samples", o.voronoi_samples, 1, 32)?;
    let integration = IntegrationGrid {
        cells_per_spacing: bounded("operators.integration_cells", o.integration_cells, 1, 32)?,
        order: bounded("operators.integration_order", o.integration_order, 1, 12)?,
    };
    let settings = OperatorSettings {
        gradient,
        volumes: o.volumes,
        integration,
        correction,
        tolerance: o.correction_tolerance,
        voronoi_samples,
        embedded_boundary: o.embedded_boundary,
        cracks: super::settings_crack::cracks(case)?,
    };
    // The library's own rules, named by the key that chose them.
    settings
        .spec(SearchMethod::default())
        .check(case.cloud.grading.is_some())
        .map_err(|conflict| {
            let (key, hint) = match conflict {
                SpecConflict::IntegratedVolumesGraded => {
                    ("operators.volumes", " (remove cloud.grading)")
                }
                _ => ("operators.correction", ""),
            };
            InputError::key(key, format!("{conflict}{hint}"))
        })?;
    Ok(settings)
}

/// `value` of `key` as a count in `[low, high]`.
fn bounded(key: &str, value: i64, low: i64, high: i64) -> Result<usize, InputError> {
    if (low..=high).contains(&value) {
        Ok(value as usize)
    } else {
        Err(InputError::key(
            key,
            format!("must be between {low} and {high}, got {value}"),
        ))
    }
}

fn kernel_kind(name: KernelName) -> KernelKind {
    match name {
        KernelName::CubicSpline => KernelKind::CubicSpline,
        KernelName::QuinticSpline => KernelKind::QuinticSpline,
        KernelName::WendlandC2 => KernelKind::WendlandC2,
        KernelName::WendlandC4 => KernelKind::WendlandC4,
    }
}

/// A cloud generation error as bad input, naming the key it comes from.
pub fn cloud_error(e: CloudError) -> InputError {
    let key = match &e {
        CloudError::InvalidSpacing(_)
        | CloudError::SpacingTooLarge { .. }
        | CloudError::TooManySites { .. } => "cloud.spacing",
        CloudError::InvalidJitter(_) => "cloud.jitter",
        CloudError::InvalidGrading { .. }
        | CloudError::GradingTooFine { .. }
        | CloudError::GradingUnsupported(_) => "cloud.grading",
        CloudError::UnboundedDomain | CloudError::EmptyDomain { .. } => "domain",
        CloudError::NonFinitePoint { .. }
        | CloudError::CoincidentPoints { .. }
        | CloudError::Degenerate { .. } => "cloud.file",
        _ => "domain",
    };
    InputError::key(key, e)
}
