//! A panic inside a model never crosses the C boundary: the generic layer catches it, answers
//! fmi2Error, and leaves the instance in the error state, where stepping is refused and the
//! getters and fmi2FreeInstance still work. Run on Linux and, cross-compiled, under Wine
//! (`tests/win64/run.sh`): the Windows build unwinds through its own unwinder.

use crate::fmu::road_profile::RoadProfile;
use fmi2::export::codec::{ByteReader, ByteWriter};
use fmi2::export::functions::*;
use fmi2::export::model::{Experiment, Interface, Model, ModelInfo};
use fmi2::types::*;

/// RoadProfile's model, whose `do_step` panics from [`PANIC_AT`] s on.
#[derive(Clone, Debug)]
struct Panicking(RoadProfile);

/// The communication point from which `do_step` panics, s.
const PANIC_AT: f64 = 0.5;

impl Model for Panicking {
    const INFO: &'static ModelInfo = RoadProfile::INFO;

    fn new() -> Self {
        Panicking(RoadProfile::new())
    }
    fn initialize(&mut self, start: f64, interface: Interface) -> Result<String, String> {
        self.0.initialize(start, interface)
    }
    fn is_running(&self) -> bool {
        self.0.is_running()
    }
    fn time(&self) -> Option<f64> {
        self.0.time()
    }
    fn do_step(&mut self, t: f64, h: f64) -> Result<(), String> {
        assert!(t < PANIC_AT, "a deliberate panic at t = {t} s");
        self.0.do_step(t, h)
    }
    fn get_real(&mut self, index: usize) -> Result<f64, String> {
        self.0.get_real(index)
    }
    fn get_integer(&mut self, index: usize) -> Result<i32, String> {
        self.0.get_integer(index)
    }
    fn get_boolean(&mut self, index: usize) -> Result<bool, String> {
        self.0.get_boolean(index)
    }
    fn set_real(&mut self, index: usize, value: f64) -> Result<(), String> {
        self.0.set_real(index, value)
    }
    fn set_integer(&mut self, index: usize, value: i32) -> Result<(), String> {
        self.0.set_integer(index, value)
    }
    fn set_boolean(&mut self, index: usize, value: bool) -> Result<(), String> {
        self.0.set_boolean(index, value)
    }
    fn save(&self, w: &mut ByteWriter) {
        self.0.save(w)
    }
    fn load(r: &mut ByteReader<'_>, experiment: Experiment, running: bool) -> Result<Self, String> {
        RoadProfile::load(r, experiment, running).map(Panicking)
    }
}

#[test]
fn a_panic_in_the_model_is_fmi2_error_and_the_error_state() {
    let callbacks = fmi2CallbackFunctions {
        logger: None,
        allocate_memory: None,
        free_memory: None,
        step_finished: None,
        component_environment: std::ptr::null_mut(),
    };
    let guid = std::ffi::CString::new(Panicking::INFO.guid).expect("guid");
    // SAFETY: the calls follow the FMI 2.0 sequence on the instance they create, with valid
    // pointers and array lengths.
    unsafe {
        let c = fmi2Instantiate::<Panicking>(
            c"panics".as_ptr(),
            FMI2_COSIMULATION,
            guid.as_ptr(),
            std::ptr::null(),
            &callbacks,
            FMI2_FALSE,
            FMI2_FALSE,
        );
        assert!(!c.is_null());
        assert_eq!(fmi2SetupExperiment::<Panicking>(c, 0, 0.0, 0.0, 0, 0.0), 0);
        assert_eq!(fmi2EnterInitializationMode::<Panicking>(c), 0);
        assert_eq!(fmi2ExitInitializationMode::<Panicking>(c), 0);
        let h = 0.125;
        for k in 0..4 {
            assert_eq!(
                fmi2DoStep::<Panicking>(c, k as f64 * h, h, FMI2_TRUE),
                0,
                "step {k}"
            );
        }
        // The fifth step panics inside the model: fmi2Error, not an unwind into the caller.
        assert_eq!(fmi2DoStep::<Panicking>(c, PANIC_AT, h, FMI2_TRUE), 3);
        // The instance is in the error state: stepping is refused, the getters still answer
        // (FMI 2.0 allows them in the error state, for diagnosis) ...
        assert_eq!(fmi2DoStep::<Panicking>(c, PANIC_AT, h, FMI2_TRUE), 3);
        let (vr, mut x) = (0u32, f64::NAN);
        assert_eq!(fmi2GetReal::<Panicking>(c, &vr, 1, &mut x), 0);
        assert!(x.is_finite());
        // ... and it can still be freed.
        fmi2FreeInstance::<Panicking>(c);
    }
}
