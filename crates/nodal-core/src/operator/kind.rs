//! [`GradientKind`]: which classical gradient to build.

/// The gradients of `docs/theory.md` §2, all built in difference form by
/// [`build_gradient`](super::build_gradient).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum GradientKind {
    /// Plain SPH, `a_ij = V_j ∇W_ij` ([`sph_row`](super::sph_row)). Not linearly consistent.
    Sph,
    /// Shepard-renormalised SPH ([`rsph0_row`](super::rsph0_row)). Not linearly consistent.
    Rsph0,
    /// Randles–Libersky / Bonet–Lok corrected SPH ([`rsph1_row`](super::rsph1_row)). Linearly
    /// consistent.
    Rsph1,
    /// Order-1 moving least squares, diffuse derivative ([`mls_row`](super::mls_row)). Linearly
    /// consistent.
    Mls,
    /// Order-2 moving least squares, diffuse derivative ([`mls2_row`](super::mls2_row)).
    /// Quadratically consistent: exact on quadratic fields, which a bending section carries.
    Mls2,
    /// The dual gradient of the nodal volumes, `a_ji = −(∂V_i/∂x_j)/V_j`
    /// ([`volume_gradient`](super::volume_gradient), `docs/theory.md` §5): built from volume
    /// derivatives by [`discretise`](crate::discretise::discretise), not by
    /// [`build_gradient`](super::build_gradient). Compatible by construction; linearly
    /// consistent with partition-of-unity volumes only.
    Volume,
}

impl GradientKind {
    /// The classical kinds, built from kernels and volumes by
    /// [`build_gradient`](super::build_gradient), in declaration order.
    pub const CLASSICAL: [GradientKind; 5] = [
        GradientKind::Sph,
        GradientKind::Rsph0,
        GradientKind::Rsph1,
        GradientKind::Mls,
        GradientKind::Mls2,
    ];

    /// Every kind, in declaration order.
    pub const ALL: [GradientKind; 6] = [
        GradientKind::Sph,
        GradientKind::Rsph0,
        GradientKind::Rsph1,
        GradientKind::Mls,
        GradientKind::Mls2,
        GradientKind::Volume,
    ];

    /// Lower-case name: "sph", "rsph0", "rsph1", "mls", "mls2", "volume".
    pub fn name(self) -> &'static str {
        match self {
            GradientKind::Sph => "sph",
            GradientKind::Rsph0 => "rsph0",
            GradientKind::Rsph1 => "rsph1",
            GradientKind::Mls => "mls",
            GradientKind::Mls2 => "mls2",
            GradientKind::Volume => "volume",
        }
    }

    /// The kind whose [`name`](Self::name) is `s` (exact match), if any.
    pub fn from_name(s: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|k| k.name() == s)
    }

    /// `true` for the kernel gradients that are exact on linear fields (RSPH1, MLS, MLS2); the
    /// volume gradient's consistency depends on the volumes.
    pub fn is_linearly_consistent(self) -> bool {
        matches!(
            self,
            GradientKind::Rsph1 | GradientKind::Mls | GradientKind::Mls2
        )
    }
}

impl std::fmt::Display for GradientKind {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}
