//! What the quarter car and the rover corner declare alike: the wheel, its contact with the
//! terrain, the soil and the road, as rows of their tables and the enumeration types they use.
//! Both models bind these rows to the same `lunar_rover::params::Params` fields, so one row
//! here is one variable in both FMUs, with the same name, unit, range and start.

use super::shared::item;
use crate::table::*;

/// `ContactModel`: how the wheel meets the ground.
pub const CONTACT_MODEL: EnumType = EnumType {
    name: "ContactModel",
    description: "Wheel-terrain contact model",
    items: &[
        RIGID,
        SOIL,
        item(
            "soil_hysteretic",
            3,
            "Deformable soil with plastic memory and elastic unloading: a 1-D node grid, loading, unloading, ruts (MODEL.md 3.2)",
        ),
    ],
};

/// The rigid contact, item of [`CONTACT_MODEL`] and [`CORNER_CONTACT_MODEL`].
const RIGID: EnumItem = item(
    "rigid",
    1,
    "Rigid wheel on a rigid road: road envelope and a stiff one-sided penalty contact (MODEL.md 3.1)",
);
/// The point soil contact, item of [`CONTACT_MODEL`] and [`CORNER_CONTACT_MODEL`].
const SOIL: EnumItem = item(
    "soil",
    2,
    "Point contact on deformable soil with a chosen load law (MODEL.md 2)",
);

/// `CornerContactModel`: the contacts of [`CONTACT_MODEL`] a rover corner provides, with the
/// same values; not the hysteretic soil, whose node memory belongs to one wheel's path (a
/// rear wheel does not run in the front wheel's rut).
pub const CORNER_CONTACT_MODEL: EnumType = EnumType {
    name: "CornerContactModel",
    description: "Wheel-terrain contact model of a rover corner",
    items: &[RIGID, SOIL],
};

/// `LoadLaw`: the load-sinkage law of the point soil contact, `Fz = F*sqrt(2r)*b*ks*z^(n+1/2)`.
pub const LOAD_LAW: EnumType = EnumType {
    name: "LoadLaw",
    description: "Load law of the point soil contact",
    items: &[
        item("paper", 1, "The paper's eq. 13 exactly (corrected), F = 1"),
        item(
            "bekker",
            2,
            "Bekker's rigid-wheel law, F = integral_0^1 (1-u^2)^n du (2/3 for n = 1)",
        ),
        item(
            "wong_reece",
            3,
            "Small-angle closed form of the Wong-Reece integral, F = [integral_c^1 (1-u^2)^n du]/(1-c), c = c1 + c2*|s|",
        ),
        item(
            "wong_reece_quadrature",
            4,
            "The Wong-Reece stress integrals (eq. 8, shear included) by quadrature: slip, drawbar pull DP, torque T",
        ),
    ],
};

/// `SoilPreset`: a soil parameter set (MODEL.md section 6), or `custom` for the parameters as
/// given.
pub const SOIL_PRESET: EnumType = EnumType {
    name: "SoilPreset",
    description: "Soil parameter set",
    items: &[
        item("custom", 1, "Use kc, kphi, n, cohesion and phi as given"),
        item(
            "lunar_nominal",
            2,
            "Lunar nominal soil (Bekker): n 1.0, kc 1.4 kN/m^2, kphi 820 kN/m^3, c 0.17 kPa, phi 35 deg",
        ),
        item(
            "lunar_simulant",
            3,
            "Lunar regolith simulant: n 1.0, kc 1.37, kphi 814, c 0.8 kPa, phi 37.2 deg",
        ),
        item(
            "lete_sand",
            4,
            "LETE sand: n 0.79, kc 102, kphi 5301, c 1.3 kPa, phi 31.1 deg",
        ),
        item(
            "dry_sand",
            5,
            "Dry sand: n 1.1, kc 0.99, kphi 1528.43, c 1.04 kPa, phi 28 deg",
        ),
        item(
            "sandy_loam",
            6,
            "Sandy loam: n 0.7, kc 5.27, kphi 1515.04, c 1.72 kPa, phi 29 deg",
        ),
        item(
            "clayey_soil",
            7,
            "Clayey soil: n 0.5, kc 13.19, kphi 692.15, c 4.14 kPa, phi 13 deg",
        ),
        item(
            "snow",
            8,
            "Snow: n 1.6, kc 4.37, kphi 196.72, c 1.03 kPa, phi 19.7 deg",
        ),
    ],
};

/// The rows, one per variable, named after it.
pub mod row {
    use crate::table::*;

    /// The row `r`.
    #[rustfmt::skip]
    pub const R: Variable = Variable::par_real("r", "m", 0.41, "Wheel radius").display("mm").min(0.01).max(5.0);
    /// The row `b`.
    #[rustfmt::skip]
    pub const B: Variable = Variable::par_real("b", "m", 0.23, "Wheel width").display("mm").min(0.01).max(5.0);
    /// The row `m2`.
    #[rustfmt::skip]
    pub const M2: Variable = Variable::par_real("m2", "kg", 15.0, "Unsprung mass (wheel)").min(0.01).max(1e6);
    /// The row `g`.
    #[rustfmt::skip]
    pub const G: Variable = Variable::par_real("g", "m/s2", 1.62, "Gravitational acceleration").min(0.01).max(100.0);
    /// The row `contact_model`.
    #[rustfmt::skip]
    pub const CONTACT_MODEL: Variable = Variable::par_enum("contact_model", "ContactModel", 2, "Contact model (default soil)");
    /// The row `load_law`.
    #[rustfmt::skip]
    pub const LOAD_LAW: Variable = Variable::par_enum("load_law", "LoadLaw", 1, "Load law of the point soil contact (default paper)");
    /// The row `soil_preset`.
    #[rustfmt::skip]
    pub const SOIL_PRESET: Variable = Variable::par_enum("soil_preset", "SoilPreset", 1, "Soil preset; custom uses kc, kphi, n, cohesion, phi");
    /// The row `kc`.
    #[rustfmt::skip]
    pub const KC: Variable = Variable::par_real("kc", "N/m^(n+1)", 1400.0, "Bekker cohesive modulus (soil_preset = custom; a preset replaces it)").min(-1e9).max(1e9);
    /// The row `kphi`.
    #[rustfmt::skip]
    pub const KPHI: Variable = Variable::par_real("kphi", "N/m^(n+2)", 820000.0, "Bekker frictional modulus (soil_preset = custom)").min(0.0).max(1e10);
    /// The row `n`.
    #[rustfmt::skip]
    pub const N: Variable = Variable::par_real("n", "1", 1.0, "Sinkage exponent (soil_preset = custom)").min(0.1).max(2.0);
    /// The row `cohesion`.
    #[rustfmt::skip]
    pub const COHESION: Variable = Variable::par_real("cohesion", "Pa", 170.0, "Soil cohesion (soil_preset = custom)").display("kPa").min(0.0).max(1e7);
    /// The row `phi`.
    #[rustfmt::skip]
    pub const PHI: Variable = Variable::par_real("phi", "rad", 0.6108652381980153, "Internal friction angle (35 deg; at most 86 deg) (soil_preset = custom)")
            .display("deg").min(0.0).max(1.5);
    /// The row `K`.
    #[rustfmt::skip]
    pub const SHEAR_K: Variable = Variable::par_real("K", "m", 0.0178, "Shear deformation modulus (paper j0)").display("mm").min(1e-5).max(10.0).field("shear_k");
    /// The row `c1`.
    #[rustfmt::skip]
    pub const C1: Variable = Variable::par_real("c1", "1", 0.43, "Wong-Reece thetaM coefficient, 0 <= c1 + c2 < 1").min(0.0).max(1.0);
    /// The row `c2`.
    #[rustfmt::skip]
    pub const C2: Variable = Variable::par_real("c2", "1", 0.32, "Wong-Reece thetaM slip coefficient").min(0.0).max(1.0);
    /// The row `c_s`.
    #[rustfmt::skip]
    pub const C_S: Variable = Variable::par_real("c_s", "N.s/m", 0.0, "Soil damping").min(0.0).max(1e7);
    /// The row `kt`.
    #[rustfmt::skip]
    pub const KT: Variable = Variable::par_real("kt", "N/m", 2e6, "Rigid-road contact stiffness").min(100.0).max(1e10);
    /// The row `zeta_t`.
    #[rustfmt::skip]
    pub const ZETA_T: Variable = Variable::par_real("zeta_t", "1", 0.3, "Rigid-road contact damping ratio, ct = 2*zeta_t*sqrt(kt*m2)").min(0.0).max(10.0);
    /// The row `road_class`.
    #[rustfmt::skip]
    pub const ROAD_CLASS: Variable = Variable::par_enum("road_class", "RoadClass", 5, "ISO 8608 road class (default E)");
    /// The row `seed`.
    #[rustfmt::skip]
    pub const SEED: Variable = Variable::par_int("seed", 1, "Road random seed");
    /// The row `X0`.
    #[rustfmt::skip]
    pub const X_START: Variable = Variable::par_real("X0", "m", 0.0, "Position along the road at the start, where X starts (e.g. minus the wheelbase for a rear wheel on the front wheel's road)").min(-1e4).max(1e4).field("x0");
    /// The row `Gd_n0`.
    #[rustfmt::skip]
    pub const GD_N0: Variable = Variable::par_real("Gd_n0", "m3", 4.096e-3, "Gd(n0) for road_class = custom").min(1e-9).max(1.0).field("gd_n0");
    /// The row `w`.
    #[rustfmt::skip]
    pub const W: Variable = Variable::par_real("w", "1", 2.0, "PSD exponent for road_class = custom (2 unless road_method = harmonic)").min(0.5).max(4.0);
    /// The row `dx_road`.
    #[rustfmt::skip]
    pub const DX_ROAD: Variable = Variable::par_real("dx_road", "m", 0.01, "Road grid spacing").display("mm").min(1e-3).max(1.0);
    /// The row `n00`.
    #[rustfmt::skip]
    pub const N00: Variable = Variable::par_real("n00", "1/m", 0.011, "Road lower cut-off spatial frequency, cycle/m (at most half the ISO 8608 reference 0.1)").min(1e-4).max(0.05);
    /// The row `v`.
    #[rustfmt::skip]
    pub const V: Variable = Variable::input_real("v", "m/s", 2.7777777777777777, "Forward speed").display("km/h").min(0.0).max(30.0);
    /// The row `s`.
    #[rustfmt::skip]
    pub const S: Variable = Variable::input_real("s", "1", 0.0, "Wheel slip").min(-1.0).max(1.0);
    /// The row `q_ext`.
    #[rustfmt::skip]
    pub const Q_EXT: Variable = Variable::input_real("q_ext", "m", 0.0, "External road height (road_method = external)").display("mm").min(-100.0).max(100.0);
}
