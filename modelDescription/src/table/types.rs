//! The type definitions of a table: units ([`Unit`], [`BaseUnit`], [`DisplayUnit`]),
//! enumeration types ([`EnumType`], [`EnumItem`]) and the Rust name of an item
//! ([`variant_name`]).

/// SI base-unit exponents and the affine conversion of a `<Unit>`:
/// value_in_SI = factor * value_in_unit + offset.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BaseUnit {
    /// Exponent of kg.
    pub kg: i32,
    /// Exponent of m.
    pub m: i32,
    /// Exponent of s.
    pub s: i32,
    /// Exponent of rad.
    pub rad: i32,
    /// Factor to the SI base units (1 for every unit of this model).
    pub factor: f64,
    /// Offset to the SI base units (0 for every unit of this model).
    pub offset: f64,
}

impl BaseUnit {
    /// A coherent SI unit kg^kg * m^m * s^s * rad^rad, factor 1, offset 0.
    pub const fn si(kg: i32, m: i32, s: i32, rad: i32) -> Self {
        BaseUnit {
            kg,
            m,
            s,
            rad,
            factor: 1.0,
            offset: 0.0,
        }
    }
}

/// A `<DisplayUnit>`: value_in_display_unit = factor * value_in_unit + offset.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DisplayUnit {
    /// Display unit name, e.g. `mm`.
    pub name: &'static str,
    /// Factor from the unit to the display unit, e.g. 1000 for m to mm.
    pub factor: f64,
    /// Offset from the unit to the display unit.
    pub offset: f64,
}

/// A `<Unit>` of `<UnitDefinitions>`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Unit {
    /// Unit name as used in the `unit` attribute.
    pub name: &'static str,
    /// SI decomposition, `None` for units whose exponents are not integers (e.g. N/m^(n+1)).
    pub base: Option<BaseUnit>,
    /// Display units offered for this unit.
    pub display_units: &'static [DisplayUnit],
}

/// One `<Item>` of an enumeration type.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct EnumItem {
    /// Item name, e.g. `soil`.
    pub name: &'static str,
    /// Item value (1-based, contiguous).
    pub value: i32,
    /// Human-readable description.
    pub description: &'static str,
}

/// An enumeration `<SimpleType>` of `<TypeDefinitions>`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct EnumType {
    /// Type name, referenced by `BaseType::Enumeration`.
    pub name: &'static str,
    /// Human-readable description.
    pub description: &'static str,
    /// Items in declaration order.
    pub items: &'static [EnumItem],
}

impl EnumType {
    /// The item with value `value`, if any.
    pub fn item_by_value(&self, value: i32) -> Option<&'static EnumItem> {
        self.items.iter().find(|i| i.value == value)
    }

    /// The item named `name`, if any.
    pub fn item_by_name(&self, name: &str) -> Option<&'static EnumItem> {
        self.items.iter().find(|i| i.name == name)
    }

    /// Smallest item value.
    pub fn min_value(&self) -> Option<i32> {
        self.items.iter().map(|i| i.value).min()
    }

    /// Largest item value.
    pub fn max_value(&self) -> Option<i32> {
        self.items.iter().map(|i| i.value).max()
    }
}

/// The Rust name of an enumeration item: its name in CamelCase (`soil_hysteretic` to
/// `SoilHysteretic`, `A` to `A`).
pub fn variant_name(item: &str) -> String {
    item.split('_')
        .filter(|p| !p.is_empty())
        .map(|p| {
            let mut c = p.chars();
            match c.next() {
                Some(f) => f.to_ascii_uppercase().to_string() + c.as_str(),
                None => String::new(),
            }
        })
        .collect()
}
