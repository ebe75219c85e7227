//! The FMUs' `documentation/index.html`, generated from their variable tables: a page skeleton
//! common to every FMU of the workspace (identity, default run, variables, enumerations) around
//! the sections only one model has (the quarter car's model text and paper corrections, the
//! road profile's coupling recipe).

use crate::svg::xml_escape as esc;
use crate::vars::start_text;
use lunar_rover::model_description::{self as md, BaseType, ModelTable};
use std::fmt::Write;

/// What a page is about: the FMU and its own sections.
pub struct DocModel<'a> {
    /// The FMU's variable table.
    pub table: &'a ModelTable,
    /// Its GUID.
    pub guid: &'a str,
    /// HTML sections before the default run (what the model is).
    pub about: &'a str,
    /// HTML sections after the tables (corrections, how to use it).
    pub closing: &'a str,
}

impl DocModel<'static> {
    /// The quarter car's page.
    pub fn quarter_car() -> DocModel<'static> {
        DocModel {
            table: &md::quarter_car::TABLE,
            guid: md::GUID,
            about: MODEL_TEXT,
            closing: QUARTER_CAR_CLOSING.get_or_init(|| {
                let mut o = corrections_html();
                o.push_str(&fmpy_text());
                o
            }),
        }
    }

    /// The rover corner's page.
    pub fn rover_corner() -> DocModel<'static> {
        DocModel {
            table: &md::rover_corner::TABLE,
            guid: md::rover_corner::GUID,
            about: CORNER_TEXT,
            closing: CORNER_USAGE,
        }
    }

    /// The road profile's page.
    pub fn road_profile() -> DocModel<'static> {
        DocModel {
            table: &md::road_profile::TABLE,
            guid: md::road_profile::GUID,
            about: ROAD_TEXT,
            closing: ROAD_USAGE,
        }
    }

    /// The chassis' page.
    pub fn rover_chassis() -> DocModel<'static> {
        DocModel {
            table: &md::rover_chassis::TABLE,
            guid: md::rover_chassis::GUID,
            about: CHASSIS_TEXT,
            closing: CHASSIS_USAGE,
        }
    }
}

/// The quarter car's closing sections, rendered once.
static QUARTER_CAR_CLOSING: std::sync::OnceLock<String> = std::sync::OnceLock::new();

/// Facts about the build shown on the page.
pub struct DocContext<'a> {
    /// Inline `<svg>` of the default run.
    pub plot_svg: &'a str,
    /// (name, value, unit) of summary values of the default run.
    pub summary: &'a [(String, f64, String)],
    /// The binaries zipped into the FMU and what they need (the page lists the platforms).
    pub binaries: &'a crate::fmu_zip::Binaries,
    /// File names (under `documentation/`) of the reference result CSV and its SVG plot.
    pub reference_files: Option<(&'a str, &'a str)>,
    /// The Model Exchange run against the Co-Simulation run (models with Model Exchange).
    pub model_exchange: Option<&'a MeComparison>,
}

/// The DefaultExperiment through Model Exchange against Co-Simulation, for the page.
pub struct MeComparison {
    /// Inline `<svg>`: y1 of both runs and their difference.
    pub svg: String,
    /// Largest |y1(ME) - y1(CS)| at the communication points, m.
    pub max_difference: f64,
    /// Peak-to-peak of y1 in the Co-Simulation run, m.
    pub peak_to_peak: f64,
    /// Events the Model Exchange master located.
    pub events: usize,
    /// The master's RK4 step, s.
    pub step: f64,
}

/// The paper corrections (MODEL.md section 9), as (what the paper says, what the model does).
pub const CORRECTIONS: [(&str, &str); 7] = [
    (
        "Soil moduli are given in Pa/m<sup>n-1</sup> and kPa/m<sup>n-1</sup>, and k<sub>s</sub> is treated as dimensionless.",
        "k<sub>c</sub> = 1.4 kN/m<sup>n+1</sup> and k<sub>&phi;</sub> = 820 kN/m<sup>n+2</sup>; k<sub>s</sub> = k<sub>c</sub>/b + k<sub>&phi;</sub> has the unit N/m<sup>n+2</sup>.",
    ),
    (
        "Eq. 9 swaps &sigma;<sub>1</sub> and &sigma;<sub>2</sub> between the two integration ranges; eq. 11 carries a spurious factor 2.",
        "&sigma;<sub>1</sub> is integrated over [&theta;<sub>M</sub>, &theta;<sub>1</sub>] and &sigma;<sub>2</sub> over [&theta;<sub>2</sub>, &theta;<sub>M</sub>]; no factor 2.",
    ),
    (
        "Eq. 16 misprints eq. 13 as F<sub>z</sub> = &radic;(2 r b k<sub>s</sub>) z<sup>n+1/2</sup>; taken literally the wheel sinks 0.77 m, more than its radius.",
        "F<sub>z</sub> = F &middot; &radic;(2r) &middot; b &middot; k<sub>s</sub> &middot; z<sup>n+1/2</sup> (static sinkage 13.4 mm with the paper's law).",
    ),
    (
        "Eq. 14 (rigid road) has no road input at all.",
        "A rigid wheel on a rigid road is base-excited through the road envelope h(X) = max<sub>|&xi;|&le;r</sub>[q(X+&xi;) + &radic;(r&sup2;-&xi;&sup2;)] - r, with a stiff one-sided contact.",
    ),
    (
        "Eq. 15 leaves gravity and the static load implicit, and the wheel can never leave the ground.",
        "Gravity and the static preload are explicit; F<sub>z</sub> &ge; 0 is one-sided and the wheel flies when it lifts off (30-45 % of the time on a class E road at 10 km/h on the Moon).",
    ),
    (
        "Eq. 18 (road in time) has the wrong sign, &ldquo;=&rdquo; for &ldquo;+&rdquo;, no &radic;v, and calls Gaussian white noise &ldquo;uniformly distributed&rdquo;.",
        "q&#x2032; = -2&pi; n<sub>00</sub> v q + 2&pi; n<sub>0</sub> &radic;(G<sub>d</sub>(n<sub>0</sub>) v) w(t), discretised exactly; the default road is generated in distance (AR(1)), so it does not depend on speed or step.",
    ),
    (
        "The text gives k and c in kN/m and kN/(m/s), contradicting Table 1.",
        "Table 1 is used: k = 6260 N/m, c = 5753 N&middot;s/m.",
    ),
];

/// Renders the whole page of `model`.
pub fn index_html(model: &DocModel<'_>, ctx: &DocContext<'_>) -> String {
    let mut o = String::with_capacity(64 * 1024 + ctx.plot_svg.len());
    let table = model.table;
    let de = &table.default_experiment;
    let _ = write!(
        o,
        r#"<!DOCTYPE html>
<html lang="en">
<head>
<meta charset="utf-8">
<title>{id} &mdash; FMI 2.0 FMU</title>
<style>
body {{ font-family: "DejaVu Sans", Helvetica, Arial, sans-serif; max-width: 1000px; margin: 2em auto; padding: 0 1em; color: #222; line-height: 1.45; }}
h1 {{ font-size: 1.7em; }} h2 {{ border-bottom: 1px solid #ccc; padding-bottom: .2em; margin-top: 1.8em; }}
table {{ border-collapse: collapse; font-size: .88em; width: 100%; }}
th, td {{ border: 1px solid #d4d4d4; padding: .25em .5em; text-align: left; vertical-align: top; }}
th {{ background: #f0f0f0; }} tr:nth-child(even) td {{ background: #fafafa; }}
code, pre {{ font-family: "DejaVu Sans Mono", monospace; font-size: .92em; }}
pre {{ background: #f6f6f6; border: 1px solid #ddd; padding: .8em; overflow-x: auto; }}
.plot svg {{ max-width: 100%; height: auto; }}
</style>
</head>
<body>
<h1>{id}</h1>
<p>{desc}</p>
<p>FMI 2.0 {interfaces}, model identifier <code>{id}</code>, GUID <code>{guid}</code>.</p>
"#,
        id = esc(table.model_identifier),
        desc = esc(table.description),
        guid = esc(model.guid),
        interfaces = if table.model_exchange.is_some() {
            "Co-Simulation and Model Exchange"
        } else {
            "Co-Simulation"
        },
    );
    platforms_section(&mut o, table.model_identifier, ctx.binaries);
    o.push_str(model.about);
    o.push_str("<h2>Default run</h2>\n");
    let _ = writeln!(
        o,
        "<p>The DefaultExperiment ({} to {} s, communication step {} s, tolerance {}) with every \
         parameter at its start value, run by loading this very binary through an FMI 2.0 importer:</p>",
        de.start_time, de.stop_time, de.step_size, de.tolerance
    );
    let _ = writeln!(o, "<div class=\"plot\">\n{}</div>", ctx.plot_svg);
    if !ctx.summary.is_empty() {
        o.push_str(
            "<table style=\"width:auto\"><tr><th>quantity</th><th>value</th><th>unit</th></tr>\n",
        );
        for (name, value, unit) in ctx.summary {
            let _ = writeln!(
                o,
                "<tr><td><code>{}</code></td><td>{value:.5}</td><td>{}</td></tr>",
                esc(name),
                esc(unit)
            );
        }
        o.push_str("</table>\n");
    }
    if let Some((csv, svg)) = ctx.reference_files {
        let _ = writeln!(
            o,
            "<h2>Reference result</h2>\n<p>The reference result of the DefaultExperiment for \
             cross-checks with other tools (FMI cross-check format: y1, y2, Fz and a_w_rms at \
             every 1 ms communication point): <a href=\"{csv}\"><code>{csv}</code></a>; ten \
             signals of the same run are plotted in <a href=\"{svg}\"><code>{svg}</code></a>. \
             The packaging step also writes the cross-check trees \
             <code>fmus/2.0/cs/linux64/...</code> and <code>fmus/2.0/cs/win64/...</code> with \
             this FMU, the reference computed by that platform's binary (the same numbers), its \
             options and an input file.</p>",
            csv = esc(csv),
            svg = esc(svg)
        );
    }
    if let Some(me) = ctx.model_exchange {
        me_section(&mut o, me);
    }
    variables_table(&mut o, table);
    enumerations_table(&mut o, table);
    o.push_str(model.closing);
    o.push_str("</body>\n</html>\n");
    o
}

/// The Model Exchange section: what each interface is for, how to use ME, and the ME run of the
/// DefaultExperiment against the CS run.
fn me_section(o: &mut String, me: &MeComparison) {
    let _ = write!(
        o,
        r#"<h2>Model Exchange and Co-Simulation</h2>
<p>The same binary offers both FMI 2.0 interfaces. <b>Co-Simulation</b> integrates with the
FMU's own scheme (ETDRK4 on the <code>h_max</code> grid, touchdown and lift-off located inside its
steps, exact flight propagator), accurate at any communication step: the choice for system
co-simulation and for studies. It takes the inputs' time derivatives
(<code>fmi2SetRealInputDerivatives</code>, orders 1 and 2) and gives output derivatives (order 1 of
<code>y1 y2 v1 v2 X Fz</code>). <b>Model Exchange</b> is for tools that integrate a whole system
with one solver: the 21 continuous states (<code>y1 v1 y2 v2 X</code>, the Wk filter
<code>wk1..wk8</code>, the metric integrals) with their <code>der(...)</code>, three event
indicators (the rim's penetration: touchdown and lift-off; the unclamped contact force where the
contact is damped; the next road node, whose slope jump changes the right-hand side). Both give
exact directional derivatives (analytic; forward-mode AD through the Wong-Reece quadrature).
Contact models <code>rigid</code> and <code>soil</code> run in Model Exchange;
<code>soil_hysteretic</code> (path-dependent node memory) and <code>road_method = time_filter</code>
(white noise per internal step) are refused at <code>fmi2ExitInitializationMode</code> with the
reason: use Co-Simulation for them. Peaks and the running RMS are sampled at the points the
solver accepts (<code>fmi2CompletedIntegratorStep</code>).</p>
<pre>simulate_fmu("{id}.fmu", fmi_type="ModelExchange", solver="CVode",
             relative_tolerance=1e-8, output=["y1", "y2", "Fz", "in_contact"])</pre>
<p>The DefaultExperiment through Model Exchange with a fixed-step RK4 master ({step} s, {events}
events located by bisection on the indicators) against the Co-Simulation run above: the largest
difference of y1 at the communication points is {diff:.3e} m, {rel:.2e} of its peak-to-peak
({ptp:.4} m), the Co-Simulation run's own error at <code>h_max</code> = 1 ms included (fmpy's CVode
at a relative tolerance of 1e-8 agrees with Co-Simulation at <code>h_max</code> = 0.1 ms within
2.5e-5 of the peak-to-peak).</p>
<div class="plot">
{svg}</div>
<h3>An input that varies in time, in Model Exchange</h3>
<p>In Model Exchange an input is part of the ODE: the solver must see it wherever it evaluates
the derivatives. fmpy's <code>simulate_fmu</code> sets a table input only at the output points
and at the ends of CVode's steps, which grow to (stop_time - start_time)/50 (0.2 s for a 10 s
run): a shorter feature of the input, such as a bump fed through <code>q_ext</code>, is stepped
over or seen late. On a 50 mm, 0.5 m bump at 10 km/h (1 ms samples, 10 s) the body's motion is
then wrong by 67 % of its peak-to-peak at 1 ms output points, and the bump is missed altogether
at fmpy's default output interval. Make every sample an input event (fmpy takes a repeated time
as one: it stops the solver there and applies the input) and tighten the tolerance:</p>
<pre>t, q = np.repeat(t, 2), np.repeat(q, 2)   # every sample of q_ext an input event
signal = np.array(list(zip(t, q)), dtype=[("time", np.float64), ("q_ext", np.float64)])
simulate_fmu("{id}.fmu", fmi_type="ModelExchange", solver="CVode", relative_tolerance=1e-7,
             start_values={{"road_method": 4}}, input=signal, output_interval=1e-3)</pre>
<p>On that bump this agrees with Co-Simulation at <code>h_max</code> = 0.1 ms within 1.4e-4 of
the peak-to-peak of <code>y1</code>. A master that sets its inputs before every evaluation of
the derivatives needs nothing of this. In Co-Simulation the FMU holds each input over a
communication step (or follows its time derivatives, <code>fmi2SetRealInputDerivatives</code>):
choose a communication step no longer than the input's sample spacing.</p>
"#,
        id = esc(md::MODEL_IDENTIFIER),
        step = me.step,
        events = me.events,
        diff = me.max_difference,
        rel = me.max_difference / me.peak_to_peak,
        ptp = me.peak_to_peak,
        svg = me.svg,
    );
}

/// The paper corrections as a section.
fn corrections_html() -> String {
    let mut o = String::new();
    o.push_str("<h2>Corrections to the paper</h2>\n<p>The model starts from the paper <em>Dynamic Modeling and Vibration Analysis for the Vehicles with Rigid Wheels Based on Wheel-Terrain Interaction Mechanics</em> and corrects it as follows.</p>\n<table><tr><th>#</th><th>the paper</th><th>this model</th></tr>\n");
    for (i, (paper, model)) in CORRECTIONS.iter().enumerate() {
        let _ = writeln!(
            o,
            "<tr><td>{}</td><td>{paper}</td><td>{model}</td></tr>",
            i + 1
        );
    }
    o.push_str("</table>\n");
    o
}

const MODEL_TEXT: &str = r#"<h2>The model</h2>
<p>A quarter car of a manned lunar rover (one corner of a 660 kg vehicle with Apollo LRV wheels):
the sprung mass m<sub>1</sub> sits on a linear suspension (stiffness k, damping c) above the wheel
m<sub>2</sub>, a rigid wheel of radius r and width b rolling at speed v over deformable terrain.
Positions are absolute and positive up; the run starts at static equilibrium. The static
suspension length d0 is taken as zero, so y1 = y2 at rest and the static preload m1 g is carried
in the wheel equation.</p>
<pre>m1 y1'' = -k d - c d' + F_ext
m2 y2'' =  k d + c d' - (m1 + m2) g + Fz        d = y1 - y2</pre>
<p><b>Soil contact.</b> With sinkage z = q(X) - (y2 - r) and Bekker's pressure law
p = k<sub>s</sub> z<sup>n</sup>, k<sub>s</sub> = k<sub>c</sub>/b + k<sub>&phi;</sub>, the vertical load is
F<sub>z</sub> = F &radic;(2r) b k<sub>s</sub> z<sup>n+1/2</sup> for z &gt; 0 and 0 otherwise: the wheel
lifts off and flies. The load law F (parameter <code>load_law</code>) is the paper's (F = 1), Bekker's
rigid-wheel integral, the small-angle Wong-Reece form, or the full Wong-Reece stress integral by
Gauss-Legendre quadrature with Janosi-Hanamoto shear, which also gives drawbar pull DP and torque T
for a wheel slip s. <code>contact_model</code> also offers a rigid wheel on a rigid road (through
the road envelope, stiff one-sided contact) and a hysteretic soil with memory (plastic compaction,
elastic unloading with K<sub>e</sub>, ruts that persist).</p>
<p><b>Road.</b> ISO 8608 displacement PSD G<sub>d</sub>(n) = G<sub>d</sub>(n<sub>0</sub>)(n/n<sub>0</sub>)<sup>-w</sup>,
classes A to H (default E, the paper's road), generated in distance (exact Ornstein-Uhlenbeck on a
1 cm grid, counter-based random numbers keyed by the seed) so the same seed gives the same terrain
at any speed and step; a harmonic sum, the paper's time filter (corrected) or an external input
<code>q_ext</code> are alternatives.</p>
<p><b>Ride metrics.</b> ISO 2631-1 W<sub>k</sub>-weighted acceleration a<sub>w</sub>, its RMS, running
RMS and MTVV, VDV, crest factor; dynamic load coefficient, suspension working space, airborne
fraction, sinkage statistics; natural frequencies and damping ratios of the linearised system.</p>
"#;

const ROAD_TEXT: &str = r#"<h2>The model</h2>
<p>The road of <code>LunarRoverQuarterCar</code> as an FMU of its own, for system co-simulation.
A reference point travels at the input speed <code>v</code> (held over each communication step,
so the distance X is exact); the outputs are X, the road height <code>q</code> at the wheel, at
X + <code>x_offset</code>, and the rate <code>q_rate</code> = dq/dX &middot; v the moving wheel
sees. The profile is an ISO 8608 random road in distance, displacement PSD
G<sub>d</sub>(n) = G<sub>d</sub>(n<sub>0</sub>)(n/n<sub>0</sub>)<sup>-w</sup>, classes A to H or custom,
generated on a grid of <code>dx_road</code> as an exact Ornstein-Uhlenbeck process
(<code>road_method</code> = ar1) or a harmonic sum (harmonic) from counter-based random numbers
keyed by <code>seed</code>: for the same method, class, grid and seed it is the quarter car's own
road, bit for bit, at any speed and step.</p>
"#;

const ROAD_USAGE: &str = r#"<h2>Coupling it</h2>
<p>Feed <code>q</code> into the <code>q_ext</code> input of a quarter car whose
<code>road_method</code> is external, and the same speed into both FMUs. For a vehicle, use one
instance per axle, each with its own <code>x_offset</code> (0 at the front axle, minus the
wheelbase at the rear) and the same seed: every wheel then rolls over the same road.</p>
<pre>from fmpy import simulate_fmu
res = simulate_fmu("RoadProfile.fmu", start_values={"road_class": 5, "seed": 7},
                   output=["X", "q", "q_rate"])</pre>
"#;

const CORNER_TEXT: &str = r#"<h2>The model</h2>
<p>One corner of a lunar rover as a part of a system of FMUs: the wheel of
<code>LunarRoverQuarterCar</code> (mass m2, radius r, width b) on its suspension (k, c) and its
contact with the ground (rigid, or the point contact on deformable soil with the paper's, Bekker's or
Wong-Reece's load law), with the sprung mass replaced by the chassis. Force/displacement coupling:
the inputs <code>z_a</code> and <code>v_a</code> are the height and velocity of the suspension's
attachment point on the chassis, deviations from static, held over each communication step; the
output <code>F</code> is the suspension's force on the chassis, up, a deviation from its static value
<code>F_static</code> = m1&middot;g, with m1 the corner's share of the sprung mass. So all coupling
variables are zero at rest, and a master that starts them at zero starts at the exact static
equilibrium. The wheel is integrated by the classical RK4 at steps of at most <code>h_max</code>.</p>
<p><b>Where the wheel is.</b> At <code>X0</code> + <code>x_offset</code> + the distance travelled
at the input speed <code>v</code>: X0 is the vehicle's start (its front axle), x_offset the wheel's
position from it (minus the wheelbase for a rear wheel, which so rolls over the front wheel's road a
wheelbase later). <code>track</code> = 0 rolls on the road of <code>seed</code>, 1 on the road of
seed + 1000003: the same ISO 8608 spectrum, independent of the left track (see the README on the
choice). The hysteretic soil is not offered: its node memory belongs to one wheel's path, and a
rear wheel would not run in the front wheel's rut. <code>road_method</code> = external takes the road
height from the input <code>q_ext</code> instead (a bump under one wheel, a road FMU).</p>
"#;

const CORNER_USAGE: &str = r#"<h2>Coupling it</h2>
<p>Four corners and one <code>LunarRoverChassis</code> make the rover: connect the chassis'
<code>z_FL</code>, <code>v_FL</code> to the front-left corner's <code>z_a</code>, <code>v_a</code>,
and the corner's <code>F</code> to the chassis' <code>F_FL</code>, likewise for FR, RL, RR. Packaging
writes the whole system as <code>LunarRover.ssp</code>, with every corner's parameters.</p>
"#;

const CHASSIS_TEXT: &str = r#"<h2>The model</h2>
<p>The body of a lunar rover of the Apollo LRV class as a rigid body in heave z, pitch &theta; and
roll &phi;, for the system co-simulation of one chassis FMU and four corner FMUs
(<code>LunarRoverCorner</code>): its inputs are the suspension forces of the four corners on the
body at their attachment points, <code>F_FL F_FR F_RL F_RR</code> (N, up), its outputs the height
and velocity of each attachment point, <code>z_FL v_FL ... z_RR v_RR</code>, which the corners take
as their suspension's top. Those outputs are states: they depend on no input, so the corners'
direct feedthrough closes no algebraic loop. Every quantity is a deviation from static
equilibrium (the corners' static suspension forces carry the weight), and the signs are ISO
8855's: x forward, y left, z up, pitch positive <b>nose down</b>, roll positive <b>left side
up</b>; the point (x, y) from the centre of gravity is at z - x&theta; + y&phi;.</p>
<pre>M z'' = &Sigma; F_i      I_pitch &theta;'' = -&Sigma; x_i F_i      I_roll &phi;'' = &Sigma; y_i F_i
corners at (&plusmn;wheelbase/2, &plusmn;track/2), seats at (x_seat, &plusmn;y_seat)</pre>
<p><b>Numbers.</b> The Apollo LRV (NASA, NASM): 650-700 kg loaded with two crew, tools and samples,
so a sprung mass M = 600 kg without the four wheels; wheelbase 7.5 ft = 2.29 m, track 6 ft =
1.83 m. The moments of inertia and the seat positions are <b>estimates</b> (no value is
published): the chassis as a 3.0 m &times; 1.1 m plate of 150 kg, two crew of about 175 kg near
the middle and 100 kg of payload at the ends give I_pitch = 300 kg&middot;m&sup2; and
I_roll = 85 kg&middot;m&sup2;; the seats 0.15 m aft of the centre of gravity, 0.33 m to either side.</p>
<p><b>A communication step</b> from t to t + h is integrated by the classical RK4 at
ceil(h / <code>h_max</code>) equal sub-steps. Over it the force of corner i is the held input
corrected by the chassis' own motion since t,
F_i(&tau;) = F_i + k_coupling (z_i(t) - z_i(&tau;)) + c_coupling (v_i(t) - v_i(&tau;)): a
linear-implicit prediction of the corner's suspension force (the defaults are the corner's
suspension, k = 6260 N/m and c = 5753 N&middot;s/m), which keeps the explicit force/displacement
coupling stable with a light body; with both 0 the forces are held exactly. The accelerations
<code>a_heave a_pitch a_roll a_seat_L a_seat_R</code> are those of the current input forces, held.</p>
<p><b>Ride.</b> At each seat the vertical acceleration, its ISO 2631-1 W<sub>k</sub>-weighted value
<code>a_w</code> (the filter's states integrated with the body), the weighted RMS since the start,
the VDV and the MTVV (maximum running RMS over <code>rms_window</code>, fed every
<code>h_max</code>); the RMS and peak pitch and roll. The default run below applies a step force
F_FL = 10 N under the front left corner from t = 0 to the free body (no corners): the front left
corner rises fastest, the nose lifts (pitch &lt; 0) and the left side rises (roll &gt; 0).</p>
"#;

const CHASSIS_USAGE: &str = r#"<h2>Coupling it</h2>
<p>Connect each corner FMU's suspension force on the body to <code>F_&lt;corner&gt;</code> and
<code>z_&lt;corner&gt;</code>, <code>v_&lt;corner&gt;</code> back to the corner's attachment inputs
(corners FL, FR, RL, RR: front left, front right, rear left, rear right). Set
<code>k_coupling</code> and <code>c_coupling</code> to the corners' suspension stiffness and damping
(the defaults are the quarter car's Table 1 values), or to 0 to hold the forces over a step. The
parameters must describe the same vehicle as the corners (in the monolithic rover, each corner carries M/4 of the body statically).</p>
<pre>from fmpy import simulate_fmu
res = simulate_fmu("LunarRoverChassis.fmu", start_values={"F_FL": 10.0},
                   output=["z_FL", "pitch", "roll", "a_seat_L", "a_w_rms_L"])</pre>
"#;

fn variables_table(o: &mut String, table: &ModelTable) {
    o.push_str("<h2>Variables</h2>\n<table><tr><th>name</th><th>type</th><th>causality</th><th>variability</th><th>unit</th><th>start</th><th>description</th></tr>\n");
    for v in table.variables {
        let ty = match v.base {
            BaseType::Enumeration(t) => format!("Enumeration {t}"),
            other => other.element().to_string(),
        };
        let unit = match (v.unit, v.display_unit) {
            (Some(u), Some(d)) => format!("{u} (display {d})"),
            (Some(u), None) => u.to_string(),
            _ => String::new(),
        };
        let _ = writeln!(
            o,
            "<tr><td><code>{}</code></td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td></tr>",
            esc(v.name),
            esc(&ty),
            v.causality.as_str(),
            v.variability.as_str(),
            esc(&unit),
            esc(&start_text(v)),
            esc(v.description)
        );
    }
    o.push_str("</table>\n");
}

fn enumerations_table(o: &mut String, table: &ModelTable) {
    o.push_str(
        "<h2>Enumerations</h2>\n<table><tr><th>type</th><th>items (value = name)</th></tr>\n",
    );
    for t in table.enum_types {
        let items: Vec<String> = t
            .items
            .iter()
            .map(|i| format!("{} = <code>{}</code>", i.value, esc(i.name)))
            .collect();
        let _ = writeln!(
            o,
            "<tr><td><code>{}</code><br>{}</td><td>{}</td></tr>",
            esc(t.name),
            esc(t.description),
            items.join(", ")
        );
    }
    o.push_str("</table>\n");
}

fn fmpy_text() -> String {
    let id = md::MODEL_IDENTIFIER;
    format!(
        r#"<h2>Using it with FMPy</h2>
<pre>pip install fmpy
python -m fmpy info {id}.fmu
python -m fmpy validate {id}.fmu
python -m fmpy simulate {id}.fmu --output-file run.csv</pre>
<p>From Python, with parameters by name (enumerations by item value):</p>
<pre>from fmpy import simulate_fmu
res = simulate_fmu("{id}.fmu",
                   start_values={{"contact_model": 2, "road_class": 5, "v": 10 / 3.6}},
                   output=["y1", "y2", "q", "a1", "Fz", "a_w_rms"])
print(res["a_w_rms"][-1])</pre>
<p>Without <code>stop_time</code> and <code>output_interval</code>, FMPy takes them from the
DefaultExperiment. Set <code>v</code>, <code>s</code>, <code>F_ext</code> and <code>q_ext</code> as inputs
(e.g. from another FMU); <code>k</code> and <code>c</code> are tunable between steps.</p>
"#
    )
}

/// The platforms the FMU carries a binary for, what each needs, and the known limits.
fn platforms_section(o: &mut String, id: &str, b: &crate::fmu_zip::Binaries) {
    let id = esc(id);
    o.push_str(
        "<h2>Platforms</h2>\n<table><tr><th>platform</th><th>binary</th><th>needs</th></tr>\n",
    );
    let _ = writeln!(
        o,
        "<tr><td>linux64 (x86-64 Linux)</td><td><code>binaries/linux64/{id}.so</code></td>\
         <td>only glibc's own libraries (libc, libm, libpthread, libdl, the loader); highest symbol version {}</td></tr>",
        esc(&b.linux64_text)
    );
    match &b.win64 {
        Some((_, text)) => {
            let _ = writeln!(
                o,
                "<tr><td>win64 (x86-64 Windows)</td><td><code>binaries/win64/{id}.dll</code></td>\
                 <td>{}</td></tr>",
                esc(text)
            );
        }
        None => o.push_str(
            "<tr><td>win64</td><td>none in this build</td><td>this FMU was built with \
             <code>--host-only</code>, or where the Windows toolchain could not be made</td></tr>\n",
        ),
    }
    o.push_str(
        "</table>\n<p>Both binaries are built from the same sources and compute the same \
         numbers, bit for bit; an FMU state saved by one restores in the other. No macOS binary: \
         no macOS SDK can be had where the FMUs are built. No 32-bit binaries.</p>\n",
    );
}

#[cfg(test)]
mod tests {
    use super::*;

    fn binaries(glibc: &str, win64: bool) -> crate::fmu_zip::Binaries {
        crate::fmu_zip::Binaries {
            linux64: Vec::new(),
            linux64_text: glibc.to_string(),
            win64: win64.then(|| (Vec::new(), "imports only KERNEL32.dll".to_string())),
        }
    }

    #[test]
    fn page_lists_every_variable_and_correction() {
        let summary = vec![("a_w_rms".to_string(), 0.5, "m/s2".to_string())];
        let html = index_html(
            &DocModel::quarter_car(),
            &DocContext {
                plot_svg: "<svg xmlns=\"http://www.w3.org/2000/svg\"></svg>",
                summary: &summary,
                binaries: &binaries("GLIBC_2.34", true),
                reference_files: Some(("M_ref.csv", "M_ref.svg")),
                model_exchange: None,
            },
        );
        for v in md::VARIABLES {
            assert!(
                html.contains(&format!("<tr><td><code>{}</code></td>", esc(v.name))),
                "variable {} missing",
                v.name
            );
        }
        let vars_section = html
            .split("<h2>Variables</h2>")
            .nth(1)
            .and_then(|s| s.split("<h2>").next())
            .unwrap_or("");
        assert_eq!(
            vars_section.matches("<tr><td>").count(),
            md::VARIABLES.len(),
            "one row per variable"
        );
        for i in 1..=CORRECTIONS.len() {
            assert!(html.contains(&format!("<tr><td>{i}</td>")));
        }
        assert!(
            html.contains("simulate_fmu") && html.contains(md::GUID) && html.contains("GLIBC_2.34")
        );
        assert!(html.contains("<svg"));
        assert!(html.contains("href=\"M_ref.csv\"") && html.contains("href=\"M_ref.svg\""));
        let host_only = index_html(
            &DocModel::quarter_car(),
            &DocContext {
                plot_svg: "",
                summary: &[],
                binaries: &binaries("GLIBC_2.34", false),
                reference_files: None,
                model_exchange: None,
            },
        );
        assert!(!host_only.contains("binaries/win64/"));
        assert!(host_only.contains("none in this build"));
    }

    /// The page of a component FMU (no plot, no summary), after checking what every
    /// component's page has: every variable, its name, GUID and binary, and none of the
    /// quarter car's own sections.
    fn component_page(model: &DocModel<'static>) -> String {
        let html = index_html(
            model,
            &DocContext {
                plot_svg: "<svg xmlns=\"http://www.w3.org/2000/svg\"></svg>",
                summary: &[],
                binaries: &binaries("GLIBC_2.14", true),
                reference_files: None,
                model_exchange: None,
            },
        );
        let id = model.table.model_identifier;
        for v in model.table.variables {
            assert!(
                html.contains(&format!("<tr><td><code>{}</code></td>", esc(v.name))),
                "{id}: variable {} missing",
                v.name
            );
        }
        assert!(html.contains(&format!("<h1>{id}</h1>")), "{id}");
        assert!(html.contains(model.guid), "{id}");
        assert!(html.contains(&format!("binaries/linux64/{id}.so")), "{id}");
        assert!(html.contains(&format!("binaries/win64/{id}.dll")), "{id}");
        assert!(html.contains("imports only KERNEL32.dll"), "{id}");
        assert!(!html.contains("Corrections to the paper"), "{id}");
        html
    }

    #[test]
    fn road_profile_page_is_its_own() {
        let html = component_page(&DocModel::road_profile());
        assert!(html.contains("<code>ProfileMethod</code>") && html.contains("q_ext"));
        assert!(!html.contains("contact_model"));
    }

    #[test]
    fn rover_chassis_page_is_its_own() {
        let html = component_page(&DocModel::rover_chassis());
        assert!(
            html.contains("FMI 2.0 Co-Simulation,"),
            "Co-Simulation only"
        );
        assert!(html.contains("<b>estimates</b>") && html.contains("7.5 ft = 2.29 m"));
        assert!(!html.contains("q_ext"));
    }

    #[test]
    fn rover_corner_page_is_its_own() {
        let html = component_page(&DocModel::rover_corner());
        assert!(html.contains("<code>CornerContactModel</code>"));
        assert!(html.contains("F_static") && html.contains("LunarRover.ssp"));
    }
}
