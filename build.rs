// Build script: for each FMU of the registry of the `model_description` crate (its table is the
// single declaration of every variable), writes into $OUT_DIR
// - <modelIdentifier>.xml: its FMI 2.0 modelDescription.xml (the schema's serde types, written
//   with quick-xml), whose guid is the FNV-1a 128 hash of the XML with a placeholder guid;
// - <module>.rs: its Rust bindings (GUID, value references, lookup tables, the Params, Inputs,
//   Outputs and Calculated structs with defaults, declared-range checks and FMI accessors),
//   included by src/model_description.rs;
// enums.rs, the enumeration types of all tables, each once; and bindings.rs, the module of each
// FMU's bindings (included by src/model_description.rs) and the `for_each_fmu!` macro.
//
// generationDateAndTime comes from SOURCE_DATE_EPOCH when set (reproducible builds).

use model_description::models::REGISTRY;
use model_description::{codegen, describe};
use std::error::Error;
use std::path::PathBuf;

fn main() -> Result<(), Box<dyn Error>> {
    println!("cargo:rerun-if-changed=build.rs");
    println!("cargo:rerun-if-env-changed=SOURCE_DATE_EPOCH");
    let out = PathBuf::from(std::env::var("OUT_DIR")?);
    let epoch = std::env::var("SOURCE_DATE_EPOCH").ok();
    for fmu in REGISTRY {
        let (module, table) = (fmu.module, fmu.table);
        let date = describe::generation_date(table, epoch.as_deref())?;
        let described = describe::build(table, &date)?;
        let xml_path = out.join(format!("{}.xml", table.model_identifier));
        std::fs::write(&xml_path, &described.xml)?;
        let xml_path = xml_path
            .to_str()
            .ok_or("OUT_DIR is not valid UTF-8")?
            .to_string();
        let source = codegen::model_module(table, &described.numbering, &described.guid, &xml_path);
        std::fs::write(out.join(format!("{module}.rs")), source)?;
    }
    let tables: Vec<_> = REGISTRY.iter().map(|f| f.table).collect();
    std::fs::write(out.join("enums.rs"), codegen::enums_module(&tables)?)?;
    std::fs::write(out.join("bindings.rs"), codegen::bindings_module(REGISTRY))?;
    Ok(())
}
