//! Loading an FMU's shared library and resolving its FMI 2.0 functions.

use std::ffi::c_void;
use std::path::{Path, PathBuf};

use fmi2::function_types::*;

use crate::logger::cstr_to_string;

/// Declares [`Fmi2Functions`] (mandatory functions as plain fields, optional ones as `Option`
/// fields, each named as its C symbol) and its resolver, from one list.
macro_rules! fmi2_functions {
    (
        mandatory { $( $(#[$mdoc:meta])* $m:ident: $mt:ty, )* }
        optional { $( $(#[$odoc:meta])* $o:ident: $ot:ty, )* }
    ) => {
        /// The FMI 2.0 functions of one loaded binary: every common and Co-Simulation function
        /// (mandatory), and the Model Exchange functions where the binary exports them.
        ///
        /// The function types are those of `fmi2::function_types`; the pointers stay valid while
        /// the [`FmuLibrary`] they came from is alive.
        #[allow(non_snake_case)]
        #[derive(Clone, Copy)]
        pub struct Fmi2Functions {
            $( $(#[$mdoc])* pub $m: $mt, )*
            $( $(#[$odoc])* pub $o: Option<$ot>, )*
        }

        impl Fmi2Functions {
            /// The names of the mandatory functions, in declaration order.
            pub const MANDATORY: &'static [&'static str] = &[$(stringify!($m)),*];
            /// The names of the optional (Model Exchange) functions, in declaration order.
            pub const OPTIONAL: &'static [&'static str] = &[$(stringify!($o)),*];

            /// The optional functions this binary does not export, in declaration order.
            pub fn missing_optional(&self) -> Vec<&'static str> {
                let mut missing = Vec::new();
                $(
                    if self.$o.is_none() {
                        missing.push(stringify!($o));
                    }
                )*
                missing
            }

            /// Resolves every function in `lib`; `Err` with the name of every missing mandatory
            /// function.
            ///
            /// # Safety
            /// A symbol exported under an FMI 2.0 function's name has that function's C
            /// signature (what the standard requires of an FMU).
            #[allow(non_snake_case)]
            unsafe fn resolve(lib: &libloading::Library) -> Result<Fmi2Functions, Vec<&'static str>> {
                let mut missing = Vec::new();
                $(
                    // SAFETY: the signature is the standard's (guaranteed by the caller).
                    let $m = unsafe { symbol::<$mt>(lib, stringify!($m)) };
                    if $m.is_none() {
                        missing.push(stringify!($m));
                    }
                )*
                $(
                    // SAFETY: as above.
                    let $o = unsafe { symbol::<$ot>(lib, stringify!($o)) };
                )*
                match ($($m,)*) {
                    ($(Some($m),)*) => Ok(Fmi2Functions { $($m,)* $($o,)* }),
                    _ => Err(missing),
                }
            }
        }
    };
}

fmi2_functions! {
    mandatory {
        /// `const char* fmi2GetTypesPlatform(void)`.
        fmi2GetTypesPlatform: fmi2GetTypesPlatformTYPE,
        /// `const char* fmi2GetVersion(void)`.
        fmi2GetVersion: fmi2GetVersionTYPE,
        /// `fmi2SetDebugLogging(c, loggingOn, nCategories, categories[])`.
        fmi2SetDebugLogging: fmi2SetDebugLoggingTYPE,
        /// `fmi2Instantiate(name, type, guid, resourceLocation, callbacks*, visible, loggingOn)`.
        fmi2Instantiate: fmi2InstantiateTYPE,
        /// `fmi2FreeInstance(c)`.
        fmi2FreeInstance: fmi2FreeInstanceTYPE,
        /// `fmi2SetupExperiment(c, toleranceDefined, tolerance, startTime, stopTimeDefined, stopTime)`.
        fmi2SetupExperiment: fmi2SetupExperimentTYPE,
        /// `fmi2EnterInitializationMode(c)`.
        fmi2EnterInitializationMode: fmi2ComponentFunctionTYPE,
        /// `fmi2ExitInitializationMode(c)`.
        fmi2ExitInitializationMode: fmi2ComponentFunctionTYPE,
        /// `fmi2Terminate(c)`.
        fmi2Terminate: fmi2ComponentFunctionTYPE,
        /// `fmi2Reset(c)`.
        fmi2Reset: fmi2ComponentFunctionTYPE,
        /// `fmi2GetReal(c, vr[], nvr, value[])`.
        fmi2GetReal: fmi2GetRealTYPE,
        /// `fmi2GetInteger(c, vr[], nvr, value[])`.
        fmi2GetInteger: fmi2GetIntegerTYPE,
        /// `fmi2GetBoolean(c, vr[], nvr, value[])`.
        fmi2GetBoolean: fmi2GetBooleanTYPE,
        /// `fmi2GetString(c, vr[], nvr, value[])`.
        fmi2GetString: fmi2GetStringTYPE,
        /// `fmi2SetReal(c, vr[], nvr, value[])`.
        fmi2SetReal: fmi2SetRealTYPE,
        /// `fmi2SetInteger(c, vr[], nvr, value[])`.
        fmi2SetInteger: fmi2SetIntegerTYPE,
        /// `fmi2SetBoolean(c, vr[], nvr, value[])`.
        fmi2SetBoolean: fmi2SetBooleanTYPE,
        /// `fmi2SetString(c, vr[], nvr, value[])`.
        fmi2SetString: fmi2SetStringTYPE,
        /// `fmi2GetFMUstate(c, FMUstate*)`.
        fmi2GetFMUstate: fmi2GetFMUstateTYPE,
        /// `fmi2SetFMUstate(c, FMUstate)`.
        fmi2SetFMUstate: fmi2SetFMUstateTYPE,
        /// `fmi2FreeFMUstate(c, FMUstate*)`.
        fmi2FreeFMUstate: fmi2FreeFMUstateTYPE,
        /// `fmi2SerializedFMUstateSize(c, FMUstate, size*)`.
        fmi2SerializedFMUstateSize: fmi2SerializedFMUstateSizeTYPE,
        /// `fmi2SerializeFMUstate(c, FMUstate, bytes[], size)`.
        fmi2SerializeFMUstate: fmi2SerializeFMUstateTYPE,
        /// `fmi2DeSerializeFMUstate(c, bytes[], size, FMUstate*)`.
        fmi2DeSerializeFMUstate: fmi2DeSerializeFMUstateTYPE,
        /// `fmi2GetDirectionalDerivative(c, vUnknown[], nUnknown, vKnown[], nKnown, dvKnown[], dvUnknown[])`.
        fmi2GetDirectionalDerivative: fmi2GetDirectionalDerivativeTYPE,
        /// `fmi2SetRealInputDerivatives(c, vr[], nvr, order[], value[])`.
        fmi2SetRealInputDerivatives: fmi2SetRealInputDerivativesTYPE,
        /// `fmi2GetRealOutputDerivatives(c, vr[], nvr, order[], value[])`.
        fmi2GetRealOutputDerivatives: fmi2GetRealOutputDerivativesTYPE,
        /// `fmi2DoStep(c, currentCommunicationPoint, communicationStepSize, noSetFMUStatePriorToCurrentPoint)`.
        fmi2DoStep: fmi2DoStepTYPE,
        /// `fmi2CancelStep(c)`.
        fmi2CancelStep: fmi2ComponentFunctionTYPE,
        /// `fmi2GetStatus(c, kind, status*)`.
        fmi2GetStatus: fmi2GetStatusTYPE,
        /// `fmi2GetRealStatus(c, kind, value*)`.
        fmi2GetRealStatus: fmi2GetRealStatusTYPE,
        /// `fmi2GetIntegerStatus(c, kind, value*)`.
        fmi2GetIntegerStatus: fmi2GetIntegerStatusTYPE,
        /// `fmi2GetBooleanStatus(c, kind, value*)`.
        fmi2GetBooleanStatus: fmi2GetBooleanStatusTYPE,
        /// `fmi2GetStringStatus(c, kind, value*)`.
        fmi2GetStringStatus: fmi2GetStringStatusTYPE,
    }
    optional {
        /// `fmi2EnterEventMode(c)` (Model Exchange).
        fmi2EnterEventMode: fmi2ComponentFunctionTYPE,
        /// `fmi2NewDiscreteStates(c, eventInfo*)` (Model Exchange).
        fmi2NewDiscreteStates: fmi2NewDiscreteStatesTYPE,
        /// `fmi2EnterContinuousTimeMode(c)` (Model Exchange).
        fmi2EnterContinuousTimeMode: fmi2ComponentFunctionTYPE,
        /// `fmi2CompletedIntegratorStep(c, noSetFMUStatePriorToCurrentPoint, enterEventMode*, terminateSimulation*)` (Model Exchange).
        fmi2CompletedIntegratorStep: fmi2CompletedIntegratorStepTYPE,
        /// `fmi2SetTime(c, time)` (Model Exchange).
        fmi2SetTime: fmi2SetTimeTYPE,
        /// `fmi2SetContinuousStates(c, x[], nx)` (Model Exchange).
        fmi2SetContinuousStates: fmi2SetContinuousStatesTYPE,
        /// `fmi2GetDerivatives(c, derivatives[], nx)` (Model Exchange).
        fmi2GetDerivatives: fmi2GetRealArrayTYPE,
        /// `fmi2GetEventIndicators(c, eventIndicators[], ni)` (Model Exchange).
        fmi2GetEventIndicators: fmi2GetRealArrayTYPE,
        /// `fmi2GetContinuousStates(c, x[], nx)` (Model Exchange).
        fmi2GetContinuousStates: fmi2GetRealArrayTYPE,
        /// `fmi2GetNominalsOfContinuousStates(c, x_nominal[], nx)` (Model Exchange).
        fmi2GetNominalsOfContinuousStates: fmi2GetRealArrayTYPE,
    }
}

/// The function `name` of `lib` as the function pointer type `F`; `None` when `lib` does not
/// export it (or exports it as NULL).
///
/// # Safety
/// `F` is an `unsafe extern "C" fn` type, and a symbol `name` in `lib` has that signature.
unsafe fn symbol<F: Copy>(lib: &libloading::Library, name: &str) -> Option<F> {
    // `Option<fn>` is a nullable pointer (NULL is `None`): what libloading's size check expects.
    const { assert!(std::mem::size_of::<Option<F>>() == std::mem::size_of::<*mut c_void>()) };
    // SAFETY: the symbol's type is `F` (guaranteed by the caller), read as a nullable pointer.
    let sym = unsafe { lib.get::<Option<F>>(name.as_bytes()) };
    sym.ok().and_then(|s| *s)
}

/// A loaded FMU shared library and its resolved functions.
pub struct FmuLibrary {
    functions: Fmi2Functions,
    path: PathBuf,
    // Dropped (dlclose) last; every `Instance` borrows the library, so none is alive then.
    _library: libloading::Library,
}

/// Opens `path` with `RTLD_NOW | RTLD_LOCAL`: every undefined symbol of the FMU is bound at load
/// time (a binary missing one of its own dependencies fails here, not mid-simulation), and its
/// symbols stay out of the global namespace, so that several FMUs exporting the same `fmi2*`
/// names can be loaded side by side.
#[cfg(unix)]
fn open(path: &Path) -> Result<libloading::Library, libloading::Error> {
    use libloading::os::unix::{Library, RTLD_LOCAL, RTLD_NOW};
    // SAFETY: loading runs the library's initialisers, which an FMU must keep harmless.
    unsafe { Library::open(Some(path), RTLD_NOW | RTLD_LOCAL) }.map(Into::into)
}

/// Opens `path` with the platform's defaults.
#[cfg(not(unix))]
fn open(path: &Path) -> Result<libloading::Library, libloading::Error> {
    // SAFETY: loading runs the library's initialisers, which an FMU must keep harmless.
    unsafe { libloading::Library::new(path) }
}

impl FmuLibrary {
    /// Loads the shared library at `path` and resolves every FMI 2.0 common and Co-Simulation
    /// function (the error names every missing one), and the Model Exchange functions it has.
    pub fn load(path: &Path) -> Result<FmuLibrary, String> {
        let library = open(path).map_err(|e| format!("dlopen({}) failed: {e}", path.display()))?;
        // SAFETY: an FMU's symbols under the FMI 2.0 names have the standard's signatures.
        let functions = unsafe { Fmi2Functions::resolve(&library) }.map_err(|missing| {
            format!("{} does not export: {}", path.display(), missing.join(", "))
        })?;
        Ok(FmuLibrary {
            functions,
            path: path.to_path_buf(),
            _library: library,
        })
    }

    /// The resolved function pointers, for tests that call the C API directly (NULLs, misuse).
    pub fn functions(&self) -> &Fmi2Functions {
        &self.functions
    }

    /// The path the library was loaded from.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// The Model Exchange functions the library does not export (empty: it has them all).
    pub fn missing_model_exchange_functions(&self) -> Vec<&'static str> {
        self.functions.missing_optional()
    }

    /// True when the library exports every Model Exchange function.
    pub fn has_model_exchange(&self) -> bool {
        self.missing_model_exchange_functions().is_empty()
    }

    /// `fmi2GetVersion()` as a Rust string ("2.0" for a correct FMU).
    pub fn get_version(&self) -> String {
        // SAFETY: FMI requires a static NUL-terminated string.
        unsafe { cstr_to_string((self.functions.fmi2GetVersion)()) }
    }

    /// `fmi2GetTypesPlatform()` as a Rust string ("default" for a correct FMU).
    pub fn get_types_platform(&self) -> String {
        // SAFETY: FMI requires a static NUL-terminated string.
        unsafe { cstr_to_string((self.functions.fmi2GetTypesPlatform)()) }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_function_lists_are_the_standards() {
        assert_eq!(Fmi2Functions::MANDATORY, fmi2::COMMON_AND_CS_FUNCTIONS);
        assert_eq!(Fmi2Functions::OPTIONAL, fmi2::ME_FUNCTIONS);
    }

    #[test]
    fn load_reports_every_missing_symbol() {
        // The C library is a shared library that exports no FMI function.
        let libc = if cfg!(windows) {
            "msvcrt.dll"
        } else {
            "libm.so.6"
        };
        let err = FmuLibrary::load(Path::new(libc)).err().unwrap_or_default();
        assert!(
            err.starts_with(&format!("{libc} does not export: ")),
            "{err}"
        );
        for name in fmi2::COMMON_AND_CS_FUNCTIONS {
            assert!(err.contains(name), "{name} not named in {err}");
        }
        // The optional Model Exchange functions are not required.
        for name in fmi2::ME_FUNCTIONS {
            assert!(!err.contains(name), "{name} named in {err}");
        }
    }

    #[test]
    fn load_reports_a_file_that_cannot_be_opened() {
        let err = FmuLibrary::load(Path::new("/nonexistent/fmu.so"))
            .err()
            .unwrap_or_default();
        assert!(
            err.starts_with("dlopen(/nonexistent/fmu.so) failed: "),
            "{err}"
        );
    }
}
