//! [`EllipticError`]: why a problem could not be assembled or solved.

/// Why a problem could not be assembled or solved.
#[derive(Debug, thiserror::Error, Clone, PartialEq)]
#[non_exhaustive]
pub enum EllipticError {
    /// An input has the wrong length.
    #[error("{what} has {len} entries, expected {expected}")]
    LengthMismatch {
        /// Which input.
        what: &'static str,
        /// Its length.
        len: usize,
        /// The expected length.
        expected: usize,
    },
    /// A physical or numerical parameter is out of range.
    #[error("{what} must be {expected}, got {value}")]
    InvalidParameter {
        /// Which parameter.
        what: &'static str,
        /// The range it must lie in.
        expected: &'static str,
        /// The value given.
        value: f64,
    },
    /// The elasticity model does not fit the dimension.
    #[error("the {model} model needs a {needed}D discretisation, got {dimension}D")]
    ModelDimension {
        /// The model's name.
        model: &'static str,
        /// The dimension it needs.
        needed: usize,
        /// The dimension of the discretisation.
        dimension: usize,
    },
    /// Scalar problem with a body that has no Dirichlet sample: `K` is singular.
    #[error("no Dirichlet condition{}: u is defined only up to a constant (K is singular); prescribe u on at least one boundary sample{}", on_body(*body, *bodies), of_each(*bodies))]
    NoDirichlet {
        /// The first body without one, numbered as
        /// [`Bodies`](nodal_core::neighbours::Bodies).
        body: usize,
        /// The number of bodies (connected parts of the stencil graph).
        bodies: usize,
    },
    /// The Dirichlet constraints leave some rigid-body modes of a body free: `K` is singular.
    #[error("the Dirichlet constraints leave {free} of the {modes} rigid-body modes free{} (K is singular); fix more displacement components, at points not all on one line{}", on_body(*body, *bodies), of_each(*bodies))]
    RigidModesFree {
        /// Number of free rigid modes.
        free: usize,
        /// Number of rigid modes in this dimension (3 in 2D, 6 in 3D).
        modes: usize,
        /// The first body with free modes, numbered as
        /// [`Bodies`](nodal_core::neighbours::Bodies).
        body: usize,
        /// The number of bodies (connected parts of the stencil graph).
        bodies: usize,
    },
    /// Strong imposition needs the sample to sit at its node.
    #[error("strong Dirichlet at sample {sample}: x_b is {distance:.3e} away from its node {node} (more than 1e-12 h = {tolerance:.3e}); use DirichletMethod::Nitsche for boundary points off the nodes")]
    StrongDirichletOffNode {
        /// The sample.
        sample: usize,
        /// Its node `i(b)`.
        node: usize,
        /// `|x_b − x_i|`.
        distance: f64,
        /// The accepted distance.
        tolerance: f64,
    },
    /// Two samples prescribe different values to the same degree of freedom.
    #[error("samples {first} and {second} prescribe different values to component {component} of node {node}: {first_value} and {second_value}")]
    ConflictingDirichlet {
        /// The node.
        node: usize,
        /// The component (0 for scalar problems).
        component: usize,
        /// The first sample.
        first: usize,
        /// Its value.
        first_value: f64,
        /// The second sample.
        second: usize,
        /// Its value.
        second_value: f64,
    },
    /// A sparse factorisation failed.
    #[error("sparse {method} factorisation failed: {message}")]
    Factorisation {
        /// `"Cholesky"` or `"LU"`.
        method: &'static str,
        /// faer's error and a hint.
        message: String,
    },
    /// A direct solver's factor would take more memory than allowed (found by the symbolic
    /// analysis, before the factor is allocated).
    #[error("the sparse {method} factor of K is too large: {source}")]
    FactorTooLarge {
        /// `"Cholesky"` or `"LU"`.
        method: &'static str,
        /// Both figures.
        source: nodal_core::cholesky::FactorTooLarge,
    },
    /// The conjugate gradient stopped without reaching its tolerance, or met an indefinite matrix.
    #[error("conjugate gradient failed: {0}")]
    ConjugateGradient(String),
    /// Partition-of-unity volumes integrate the boundary data on a quadrature of `∂Ω`, which
    /// the domain does not have.
    #[error("partition-of-unity volumes integrate the boundary data on a quadrature of ∂Ω, which this domain does not have (boxes, and disks in 2D, have one)")]
    NoBoundaryQuadrature,
    /// The boundary samples on the shape functions of partition-of-unity volumes.
    #[error("boundary samples on the shape functions: {0}")]
    BoundarySamples(nodal_core::volume::VolumeError),
}

/// `" on body k of n (…)"` when the cloud has several bodies, nothing for one.
fn on_body(body: usize, bodies: usize) -> String {
    if bodies > 1 {
        format!(" on body {body} of {bodies} (bodies are the connected parts of the stencil graph, numbered from 0 by their lowest node)")
    } else {
        String::new()
    }
}

/// `" of each body"` when the cloud has several bodies.
fn of_each(bodies: usize) -> &'static str {
    if bodies > 1 {
        " of each body"
    } else {
        ""
    }
}

impl EllipticError {
    /// The first `(what, len, expected)` whose length differs, as [`EllipticError::LengthMismatch`].
    ///
    /// # Errors
    /// That mismatch.
    pub(crate) fn check_lengths(
        lengths: impl IntoIterator<Item = (&'static str, usize, usize)>,
    ) -> Result<(), EllipticError> {
        match lengths
            .into_iter()
            .find(|(_, len, expected)| len != expected)
        {
            Some((what, len, expected)) => Err(EllipticError::LengthMismatch {
                what,
                len,
                expected,
            }),
            None => Ok(()),
        }
    }
}
