//! What the tables of the workspace's models share: the road's enumeration types (declared once
//! for every model that has a road) and the helpers that keep the tables short.

use crate::table::*;

/// 180 / pi: factor from rad to deg.
pub const DEG_PER_RAD: f64 = 57.295_779_513_082_32;

/// A display unit with factor `factor` from its unit and no offset.
pub const fn display(name: &'static str, factor: f64) -> DisplayUnit {
    DisplayUnit {
        name,
        factor,
        offset: 0.0,
    }
}

/// A unit with its SI decomposition (`None` for non-integer exponents) and display units.
pub const fn unit(
    name: &'static str,
    base: Option<BaseUnit>,
    display_units: &'static [DisplayUnit],
) -> Unit {
    Unit {
        name,
        base,
        display_units,
    }
}

/// SI decomposition kg^kg * m^m * s^s * rad^rad.
pub const fn si(kg: i32, m: i32, s: i32, rad: i32) -> Option<BaseUnit> {
    Some(BaseUnit::si(kg, m, s, rad))
}

/// The `<LogCategories>` every model of the workspace declares, in order: `logEvents` (with
/// the model's own `events` description) and the status and call categories the generic FMI
/// layer logs.
#[rustfmt::skip]
pub const fn log_categories(events: &'static str) -> [LogCategory; 7] {
    [
        LogCategory { name: "logEvents", description: events },
        LogCategory { name: "logStatusWarning", description: "Calls returning fmi2Warning (e.g. an ignored invalid tolerance)" },
        LogCategory { name: "logStatusDiscard", description: "Calls returning fmi2Discard (always delivered)" },
        LogCategory { name: "logStatusError", description: "Calls returning fmi2Error (always delivered)" },
        LogCategory { name: "logStatusFatal", description: "Calls returning fmi2Fatal (never returned by this FMU)" },
        LogCategory { name: "logAll", description: "Every message" },
        LogCategory { name: "logCalls", description: "Every FMI function call with the state it is called in" },
    ]
}

/// An enumeration item.
pub const fn item(name: &'static str, value: i32, description: &'static str) -> EnumItem {
    EnumItem {
        name,
        value,
        description,
    }
}

/// The road generators in distance, items of both [`ROAD_METHOD`] and [`PROFILE_METHOD`].
const AR1: EnumItem = item(
    "ar1",
    1,
    "Exact Ornstein-Uhlenbeck (AR(1)) profile on a distance grid",
);
/// See [`AR1`].
const HARMONIC: EnumItem = item(
    "harmonic",
    2,
    "Sum of about 1000 random-phase harmonics sampled from the ISO 8608 PSD",
);

/// The road taken from an input.
const EXTERNAL_DESCRIPTION: &str = "Road height taken from the input q_ext";

/// `RoadMethod`: how the terrain height is produced.
pub const ROAD_METHOD: EnumType = EnumType {
    name: "RoadMethod",
    description: "Road profile generator",
    items: &[
        AR1,
        HARMONIC,
        item(
            "time_filter",
            3,
            "The paper's eq. 18 (corrected): first-order filtered white noise in time",
        ),
        item("external", 4, EXTERNAL_DESCRIPTION),
    ],
};

/// `ProfileMethod`: the generators of [`ROAD_METHOD`] that give a road in distance, with the
/// same values (a road source has no time filter and no external input).
pub const PROFILE_METHOD: EnumType = EnumType {
    name: "ProfileMethod",
    description: "Road profile generator in distance",
    items: &[AR1, HARMONIC],
};

/// `RoadClass`: the ISO 8608 road classes (geometric-mean `Gd(n0)`), or `custom`.
pub const ROAD_CLASS: EnumType = EnumType {
    name: "RoadClass",
    description: "ISO 8608 road class",
    items: &[
        item("A", 1, "Gd(n0) = 16e-6 m3"),
        item("B", 2, "Gd(n0) = 64e-6 m3"),
        item("C", 3, "Gd(n0) = 256e-6 m3"),
        item("D", 4, "Gd(n0) = 1024e-6 m3"),
        item("E", 5, "Gd(n0) = 4096e-6 m3 (the paper's road)"),
        item("F", 6, "Gd(n0) = 16384e-6 m3"),
        item("G", 7, "Gd(n0) = 65536e-6 m3"),
        item("H", 8, "Gd(n0) = 262144e-6 m3"),
        item("custom", 9, "Gd(n0) and w from the parameters Gd_n0 and w"),
    ],
};

/// `CornerRoadMethod`: the generators of [`ROAD_METHOD`] a rover corner provides: the roads in
/// distance with the same values, and the external input (3 here: the items are numbered in
/// order); not the time filter, which draws white noise per time step, a road four corners
/// crossing one track could not share.
pub const CORNER_ROAD_METHOD: EnumType = EnumType {
    name: "CornerRoadMethod",
    description: "Road of a rover corner: in distance, or the input q_ext",
    items: &[AR1, HARMONIC, item("external", 3, EXTERNAL_DESCRIPTION)],
};
