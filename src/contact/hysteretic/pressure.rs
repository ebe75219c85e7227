//! The pressure-sinkage law of one soil node, written once: the force kernel, the commit of the
//! memory, the settle solver and a restored state all evaluate it here.
//!
//! Wong's repetitive-loading model on Bekker's curve: at or beyond the deepest sinkage `z_u`
//! the node has reached, virgin loading `p = ks*z^n`; below it, the elastic unloading and
//! reloading line `p = p_u - K_e*(z_u - z)` from the remembered pressure `p_u = ks*z_u^n`;
//! clipped at 0, and `p = 0` for `z <= 0`. The line reaches zero pressure at the permanent rut
//! depth `z_u - p_u/K_e`.

/// The law's constants (see the module documentation).
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) struct PressureLaw {
    /// Bekker modulus `ks = kc/b + kphi`, N/m^(n+2).
    ks: f64,
    /// Bekker sinkage exponent, -.
    n: f64,
    /// `n == 1`: the virgin pressure without `powf`.
    linear: bool,
    /// Elastic unloading/reloading stiffness `K_e`, Pa/m.
    k_e: f64,
}

impl PressureLaw {
    /// The law of Bekker modulus `ks` N/m^(n+2), exponent `n` and unloading stiffness `k_e`
    /// Pa/m (not validated).
    pub(super) fn new(ks: f64, n: f64, k_e: f64) -> PressureLaw {
        PressureLaw {
            ks,
            n,
            linear: n == 1.0,
            k_e,
        }
    }

    /// Whether `n == 1` (the force kernel then evaluates whole blocks with
    /// [`PressureLaw::linear_pressure`]).
    #[inline(always)]
    pub(super) fn is_linear(&self) -> bool {
        self.linear
    }

    /// Virgin pressure `ks*z^n` Pa at sinkage `z` m (> 0).
    #[inline]
    pub(super) fn virgin(&self, z: f64) -> f64 {
        if self.linear {
            self.ks * z
        } else {
            self.power(z)
        }
    }

    /// `ks*z^n`, Pa, out of line: kept behind the `linear` branch (the optimiser would otherwise
    /// compute the `powf` on both sides of it and select).
    #[inline(never)]
    fn power(&self, z: f64) -> f64 {
        self.ks * crate::math::powf(z, self.n)
    }

    /// The pressure `p_u` Pa a node remembers with deepest sinkage `zu` m (>= 0): the virgin
    /// pressure there, 0 for a virgin node.
    #[inline]
    pub(super) fn remembered(&self, zu: f64) -> f64 {
        if zu > 0.0 { self.virgin(zu) } else { 0.0 }
    }

    /// The unloading/reloading line at sinkage `z` m of a node with memory `zu` m, `pu` Pa
    /// (unclipped), Pa.
    #[inline(always)]
    fn elastic(&self, z: f64, zu: f64, pu: f64) -> f64 {
        pu - self.k_e * (zu - z)
    }

    /// `p` Pa where it is positive and the node at sinkage `z` m is in contact, else 0.
    #[inline(always)]
    fn clipped(z: f64, p: f64) -> f64 {
        if z > 0.0 && p > 0.0 { p } else { 0.0 }
    }

    /// Pressure Pa of a node at sinkage `z` m with memory `zu` m and `pu = remembered(zu)` Pa.
    #[inline(always)]
    pub(super) fn pressure(&self, z: f64, zu: f64, pu: f64) -> f64 {
        if self.linear {
            self.linear_pressure(z, zu, pu)
        } else {
            // The power only on the virgin branch, and only in contact.
            let p = if z >= zu && z > 0.0 {
                self.power(z)
            } else {
                self.elastic(z, zu, pu)
            };
            Self::clipped(z, p)
        }
    }

    /// [`PressureLaw::pressure`] for `n == 1`, branch-free (both lines computed, one selected:
    /// the force kernel's lanes vectorise).
    #[inline(always)]
    pub(super) fn linear_pressure(&self, z: f64, zu: f64, pu: f64) -> f64 {
        let virgin = self.ks * z;
        let elastic = self.elastic(z, zu, pu);
        Self::clipped(z, if z >= zu { virgin } else { elastic })
    }

    /// Permanent rut depth m of a node with memory `zu` m, `pu` Pa: where its unloading line
    /// reaches zero pressure, `zu - pu/K_e`, at least 0. A node carries load only beyond it.
    #[inline]
    pub(super) fn rut_depth(&self, zu: f64, pu: f64) -> f64 {
        (zu - pu / self.k_e).max(0.0)
    }
}
