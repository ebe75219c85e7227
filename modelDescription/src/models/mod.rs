//! The tables of the workspace's FMUs, and [`REGISTRY`], the one list of the FMUs that the
//! build script, packaging and the tests read.

pub mod quarter_car;
pub mod road_profile;
pub mod rover_chassis;
pub mod rover_corner;
pub mod shared;
pub mod spring_damper;
pub mod wheel;

use crate::table::ModelTable;

/// One FMU of the workspace: the names that tie its table to its code.
#[derive(Debug)]
pub struct Fmu {
    /// The Rust module of its generated bindings (`lunar_rover::model_description::<module>`)
    /// and of its adapter (`src/fmu/<module>.rs`, `lunar_rover::fmu::<module>`).
    pub module: &'static str,
    /// Its variable table; its `model_identifier` names the adapter type
    /// (`lunar_rover::fmu::<ModelIdentifier>`), the `.fmu` and the shared library.
    pub table: &'static ModelTable,
    /// The crate of its shared library, `packaging/fmus/<module>` (a `cdylib` that exports the
    /// adapter with `fmi2::export_fmi2!`).
    pub library_crate: &'static str,
    /// A model of the test suites, no part of the product: packaging builds it only when
    /// asked for the test models, and the generic suites run over it like over the others.
    pub test_only: bool,
}

/// The FMUs of the workspace, the quarter car first, the test-only models last: adding an FMU
/// is its table, its physics, its adapter, its library crate and one entry here.
pub const REGISTRY: &[Fmu] = &[
    Fmu {
        module: "quarter_car",
        table: &quarter_car::TABLE,
        library_crate: "lunar_rover_quarter_car",
        test_only: false,
    },
    Fmu {
        module: "road_profile",
        table: &road_profile::TABLE,
        library_crate: "lunar_rover_road_profile",
        test_only: false,
    },
    Fmu {
        module: "rover_corner",
        table: &rover_corner::TABLE,
        library_crate: "lunar_rover_rover_corner",
        test_only: false,
    },
    Fmu {
        module: "rover_chassis",
        table: &rover_chassis::TABLE,
        library_crate: "lunar_rover_rover_chassis",
        test_only: false,
    },
    Fmu {
        module: "spring_damper",
        table: &spring_damper::TABLE,
        library_crate: "lunar_fmu_test_spring_damper",
        test_only: true,
    },
];

/// The registered FMU whose model identifier is `id`.
pub fn fmu(id: &str) -> Option<&'static Fmu> {
    REGISTRY.iter().find(|f| f.table.model_identifier == id)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_registry_names_each_fmu_module_identifier_crate_and_state_magic_once() {
        let mut seen = std::collections::HashSet::new();
        for f in REGISTRY {
            for key in [
                f.module.to_string(),
                f.table.model_identifier.to_string(),
                f.library_crate.to_string(),
                String::from_utf8_lossy(f.table.state_magic).into_owned(),
            ] {
                assert!(seen.insert(key.clone()), "{key} is registered twice");
            }
            assert_eq!(
                fmu(f.table.model_identifier).map(|g| g.module),
                Some(f.module)
            );
        }
        assert_eq!(fmu("NoSuchModel").map(|f| f.module), None);
        // The product's FMUs first, then the test models.
        let first_test = REGISTRY.iter().position(|f| f.test_only);
        assert!(first_test.is_some_and(|i| REGISTRY[i..].iter().all(|f| f.test_only)));
        assert_eq!(REGISTRY[0].module, "quarter_car");
    }

    #[test]
    fn every_library_crate_is_in_its_folder_and_exports_its_adapter() {
        let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
        for f in REGISTRY {
            let dir = root.join("packaging/fmus").join(f.module);
            let manifest = std::fs::read_to_string(dir.join("Cargo.toml"))
                .unwrap_or_else(|e| panic!("{}: {e}", dir.display()));
            assert!(
                manifest.contains(&format!("name = \"{}\"", f.library_crate)),
                "{} does not name the crate {}",
                dir.display(),
                f.library_crate
            );
            let lib = std::fs::read_to_string(dir.join("src/lib.rs")).unwrap();
            let export = format!(
                "export_fmi2!(lunar_rover::fmu::{}::{})",
                f.module, f.table.model_identifier
            );
            assert!(lib.contains(&export), "{} lacks {export}", dir.display());
        }
    }
}
