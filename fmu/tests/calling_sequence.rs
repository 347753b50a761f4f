//! The FMI 2.0 calling-sequence table (section 4.2.4) as a test: every entry point that acts
//! on an instance is called, with valid arguments, in every state this FMU reaches. Where the
//! table allows the call, the answer is OK or a model error (never a refusal of the call
//! sequence); where it does not, it is fmi2Error with a message naming the call; nothing
//! crashes. The entry points are called directly (the FMU's crate is also an rlib).

use std::cell::RefCell;
use std::ffi::{CStr, c_char, c_int, c_void};

use rotorcrack_fmu::calling_sequence::Mode;
use rotorcrack_fmu::calling_sequence::{ALL_CALLS, ALL_MODES, Call};
use rotorcrack_fmu::ffi::*;
use rotorcrack_fmu::model_description;
use rotorcrack_fmu::variables::vr;

pub(crate) const OK: c_int = 0;
const DISCARD: c_int = 2;
pub(crate) const ERROR: c_int = 3;

thread_local! {
    /// Messages logged by the instances of this thread's test (the logger runs in the caller's
    /// thread).
    pub(crate) static LOG: RefCell<Vec<String>> = const { RefCell::new(Vec::new()) };
}

/// The FMU's logger is variadic; it always passes "%s" and one string, which the x86-64
/// System V convention hands over in the same registers as a fixed sixth argument.
unsafe extern "C" fn logger(
    _env: *mut c_void,
    _name: *const c_char,
    status: c_int,
    _category: *const c_char,
    _format: *const c_char,
    message: *const c_char,
) {
    // SAFETY: the FMU passes a NUL-terminated message
    let text = unsafe { CStr::from_ptr(message) }.to_string_lossy();
    LOG.with(|l| l.borrow_mut().push(format!("[{status}] {text}")));
}

#[repr(C)]
pub(crate) struct Callbacks {
    logger: unsafe extern "C" fn(
        *mut c_void,
        *const c_char,
        c_int,
        *const c_char,
        *const c_char,
        *const c_char,
    ),
    allocate: *const c_void,
    free: *const c_void,
    step_finished: *const c_void,
    env: *mut c_void,
}

/// Callbacks with the test's logger and no memory functions.
pub(crate) fn callbacks() -> Callbacks {
    Callbacks {
        logger,
        allocate: std::ptr::null(),
        free: std::ptr::null(),
        step_finished: std::ptr::null(),
        env: std::ptr::null_mut(),
    }
}

pub(crate) fn last_log() -> String {
    LOG.with(|l| l.borrow().last().cloned().unwrap_or_default())
}

pub(crate) fn instantiate(callbacks: &Callbacks) -> *mut c_void {
    let guid = std::ffi::CString::new(model_description::guid()).unwrap();
    // SAFETY: valid strings and callbacks that outlive the instance
    let c = unsafe {
        fmi2Instantiate(
            c"table".as_ptr(),
            1,
            guid.as_ptr(),
            std::ptr::null(),
            callbacks as *const Callbacks as *const _,
            0,
            0,
        )
    };
    assert!(!c.is_null(), "instantiate: {}", last_log());
    c
}

/// A new instance driven into `mode` (None: this state cannot be reached from outside).
fn in_mode(callbacks: &Callbacks, mode: Mode) -> Option<*mut c_void> {
    let c = instantiate(callbacks);
    // SAFETY: `c` is a live instance; arguments valid
    unsafe {
        let start = |c| {
            assert_eq!(fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0), OK);
            assert_eq!(fmi2EnterInitializationMode(c), OK);
        };
        match mode {
            Mode::Instantiated => {}
            Mode::Initialization => start(c),
            Mode::StepComplete | Mode::Terminated | Mode::StepFailed => {
                start(c);
                assert_eq!(fmi2ExitInitializationMode(c), OK, "{}", last_log());
                if mode == Mode::Terminated {
                    assert_eq!(fmi2Terminate(c), OK);
                }
                if mode == Mode::StepFailed {
                    // a speed whose unbalance force overflows: the step cannot be completed
                    let speed = 1e200;
                    assert_eq!(fmi2SetReal(c, &vr::SPEED, 1, &speed), OK, "{}", last_log());
                    assert_eq!(fmi2DoStep(c, 0.0, 1e-3, 1), DISCARD, "{}", last_log());
                }
            }
            Mode::Error => {
                // a call the table refuses puts the instance into the error state
                assert_eq!(fmi2DoStep(c, 0.0, 1e-3, 1), ERROR);
            }
            Mode::Fatal => {
                fmi2FreeInstance(c);
                return None;
            }
        }
    }
    Some(c)
}

/// Call `call` on `c` with valid arguments; returns the status.
fn invoke(c: *mut c_void, call: Call) -> c_int {
    let one = [vr::DISK_V];
    let flag = [vr::GRAVITY];
    let text_vr = [vr::MODEL_FILE];
    let mut real = [0.0f64];
    let mut int = [0 as c_int];
    let mut string = [std::ptr::null::<c_char>()];
    let empty = c"".as_ptr();
    let mut state: *mut c_void = std::ptr::null_mut();
    let mut size = 0usize;
    // SAFETY: `c` is a live instance and every array is valid for its length
    unsafe {
        match call {
            Call::SetDebugLogging => fmi2SetDebugLogging(c, 1, 0, std::ptr::null()),
            Call::SetupExperiment => fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0),
            Call::EnterInitializationMode => fmi2EnterInitializationMode(c),
            Call::ExitInitializationMode => fmi2ExitInitializationMode(c),
            Call::Terminate => fmi2Terminate(c),
            Call::Reset => fmi2Reset(c),
            Call::GetReal => fmi2GetReal(c, one.as_ptr(), 1, real.as_mut_ptr()),
            Call::GetInteger => fmi2GetInteger(c, one.as_ptr(), 0, int.as_mut_ptr()),
            Call::GetBoolean => fmi2GetBoolean(c, flag.as_ptr(), 1, int.as_mut_ptr()),
            Call::GetString => fmi2GetString(c, text_vr.as_ptr(), 1, string.as_mut_ptr()),
            Call::SetReal => {
                let speed = [10.0];
                fmi2SetReal(c, [vr::SPEED].as_ptr(), 1, speed.as_ptr())
            }
            Call::SetInteger => fmi2SetInteger(c, one.as_ptr(), 0, int.as_ptr()),
            Call::SetBoolean => fmi2SetBoolean(c, flag.as_ptr(), 0, int.as_ptr()),
            Call::SetString => fmi2SetString(c, text_vr.as_ptr(), 0, [empty].as_ptr()),
            Call::GetFmuState => {
                let s = fmi2GetFMUstate(c, &mut state);
                if s == OK {
                    fmi2FreeFMUstate(c, &mut state);
                }
                s
            }
            Call::SetFmuState
            | Call::FreeFmuState
            | Call::SerializedFmuStateSize
            | Call::SerializeFmuState
            | Call::DeSerializeFmuState => {
                // these need a state: take one in a fresh instance of the same kind is not
                // possible for every mode, so a refused fmi2GetFMUstate means the state
                // functions are refused too (they share one row of the table)
                let got = fmi2GetFMUstate(c, &mut state);
                if got != OK {
                    return got;
                }
                let s = match call {
                    Call::SetFmuState => fmi2SetFMUstate(c, state),
                    Call::FreeFmuState => fmi2FreeFMUstate(c, &mut state),
                    Call::SerializedFmuStateSize => fmi2SerializedFMUstateSize(c, state, &mut size),
                    Call::SerializeFmuState => {
                        fmi2SerializedFMUstateSize(c, state, &mut size);
                        let mut bytes = vec![0 as c_char; size];
                        fmi2SerializeFMUstate(c, state, bytes.as_mut_ptr(), size)
                    }
                    _ => {
                        fmi2SerializedFMUstateSize(c, state, &mut size);
                        let mut bytes = vec![0 as c_char; size];
                        fmi2SerializeFMUstate(c, state, bytes.as_mut_ptr(), size);
                        let mut other: *mut c_void = std::ptr::null_mut();
                        fmi2DeSerializeFMUstate(c, bytes.as_ptr(), size, &mut other)
                    }
                };
                if !state.is_null() {
                    fmi2FreeFMUstate(c, &mut state);
                }
                s
            }
            Call::GetDirectionalDerivative => fmi2GetDirectionalDerivative(
                c,
                one.as_ptr(),
                1,
                [vr::SPEED].as_ptr(),
                1,
                [1.0].as_ptr(),
                real.as_mut_ptr(),
            ),
            Call::SetRealInputDerivatives => fmi2SetRealInputDerivatives(
                c,
                [vr::SPEED].as_ptr(),
                1,
                [1].as_ptr(),
                [0.0].as_ptr(),
            ),
            Call::GetRealOutputDerivatives => {
                fmi2GetRealOutputDerivatives(c, one.as_ptr(), 1, [1].as_ptr(), real.as_mut_ptr())
            }
            Call::DoStep => fmi2DoStep(c, 0.0, 1e-3, 1),
            Call::CancelStep => fmi2CancelStep(c),
            Call::GetStatus => fmi2GetStatus(c, 0, int.as_mut_ptr()),
            Call::GetRealStatus => fmi2GetRealStatus(c, 2, real.as_mut_ptr()),
            Call::GetIntegerStatus => fmi2GetIntegerStatus(c, 0, int.as_mut_ptr()),
            Call::GetBooleanStatus => fmi2GetBooleanStatus(c, 3, int.as_mut_ptr()),
            Call::GetStringStatus => fmi2GetStringStatus(c, 0, string.as_mut_ptr()),
            Call::NotProvided => unreachable!("FMI 3.0 only, not in ALL_CALLS"),
        }
    }
}

/// Calls the table allows but this FMU does not provide: they answer fmi2Error with a reason.
const NOT_PROVIDED: [Call; 5] = [
    Call::GetDirectionalDerivative,
    Call::GetRealOutputDerivatives,
    Call::GetStatus,
    Call::GetIntegerStatus,
    Call::GetStringStatus,
];

#[test]
fn every_call_in_every_state_follows_the_fmi2_calling_sequence() {
    let callbacks = callbacks();
    let mut checked = 0;
    for mode in ALL_MODES {
        for call in ALL_CALLS {
            let Some(c) = in_mode(&callbacks, mode) else {
                continue;
            };
            LOG.with(|l| l.borrow_mut().clear());
            let status = invoke(c, call);
            let log = LOG.with(|l| l.borrow().join("\n"));
            let refused = log.contains("not allowed in the") || log.contains(" refused: ");
            if call.allowed_in(mode) {
                assert!(
                    !refused,
                    "{} in {mode:?} is allowed by the table but was refused: {log}",
                    call.name()
                );
                if NOT_PROVIDED.contains(&call) {
                    assert_eq!(status, ERROR, "{} in {mode:?}: {log}", call.name());
                    assert!(log.contains(call.name()), "{log}");
                } else {
                    // OK, or an error of the model (e.g. an output read in the error state
                    // of an instance whose model was never built), said in the log
                    assert!(
                        status == OK || status == DISCARD || (status == ERROR && !log.is_empty()),
                        "{} in {mode:?}: status {status}: {log}",
                        call.name()
                    );
                }
            } else {
                assert_eq!(status, ERROR, "{} in {mode:?}: {log}", call.name());
                assert!(
                    refused && log.contains(call.name()),
                    "{} in {mode:?}: {log}",
                    call.name()
                );
            }
            // SAFETY: `c` is live; freeing is allowed in every state
            unsafe { fmi2FreeInstance(c) };
            checked += 1;
        }
    }
    assert_eq!(checked, ALL_CALLS.len() * (ALL_MODES.len() - 1));
}

#[test]
fn a_tiny_legal_step_succeeds_and_a_state_restores_before_initialisation() {
    let callbacks = callbacks();
    let a = in_mode(&callbacks, Mode::StepComplete).unwrap();
    let mut v = [0.0];
    // SAFETY: live instances, valid arrays
    unsafe {
        assert_eq!(fmi2DoStep(a, 0.0, 1e-300, 1), OK, "{}", last_log());
        assert_eq!(fmi2DoStep(a, 1e-300, 1e-3, 1), OK, "{}", last_log());
        let mut state: *mut c_void = std::ptr::null_mut();
        assert_eq!(fmi2GetFMUstate(a, &mut state), OK);
        let mut size = 0;
        assert_eq!(fmi2SerializedFMUstateSize(a, state, &mut size), OK);
        let mut bytes = vec![0 as c_char; size];
        assert_eq!(
            fmi2SerializeFMUstate(a, state, bytes.as_mut_ptr(), size),
            OK
        );
        assert_eq!(fmi2GetReal(a, [vr::DISK_V].as_ptr(), 1, v.as_mut_ptr()), OK);
        // another instance with other parameters, restored right after instantiation (as
        // fmusim --initial-fmu-state-file does): it adopts the state's parameters and motion
        let b = instantiate(&callbacks);
        let depth = 0.4;
        assert_eq!(fmi2SetReal(b, [vr::CRACK1_DEPTH].as_ptr(), 1, &depth), OK);
        let mut restored: *mut c_void = std::ptr::null_mut();
        assert_eq!(
            fmi2DeSerializeFMUstate(b, bytes.as_ptr(), size, &mut restored),
            OK
        );
        assert_eq!(fmi2SetFMUstate(b, restored), OK, "{}", last_log());
        let mut w = [f64::NAN, f64::NAN];
        assert_eq!(
            fmi2GetReal(
                b,
                [vr::DISK_V, vr::CRACK1_DEPTH].as_ptr(),
                2,
                w.as_mut_ptr()
            ),
            OK,
            "{}",
            last_log()
        );
        assert_eq!(w[0].to_bits(), v[0].to_bits());
        let mut own = [0.0];
        fmi2GetReal(a, [vr::CRACK1_DEPTH].as_ptr(), 1, own.as_mut_ptr());
        assert_eq!(w[1], own[0]);
        // fmusim then applies its start values again: a fixed parameter set to the value the
        // state holds is a no-op, not an error
        assert_eq!(
            fmi2SetReal(b, [vr::CRACK1_DEPTH].as_ptr(), 1, own.as_ptr()),
            OK,
            "{}",
            last_log()
        );
        // and it steps on from there like the original
        assert_eq!(fmi2DoStep(b, 1e-300 + 1e-3, 1e-3, 1), OK, "{}", last_log());
        assert_eq!(fmi2DoStep(a, 1e-300 + 1e-3, 1e-3, 1), OK);
        fmi2GetReal(a, [vr::DISK_V].as_ptr(), 1, v.as_mut_ptr());
        fmi2GetReal(b, [vr::DISK_V].as_ptr(), 1, w.as_mut_ptr());
        assert_eq!(w[0].to_bits(), v[0].to_bits());
        // another value can no longer take effect: refused, with the value it has
        let other = own[0] + 0.1;
        assert_eq!(
            fmi2SetReal(b, [vr::CRACK1_DEPTH].as_ptr(), 1, &other),
            ERROR
        );
        let log = last_log();
        assert!(
            log.contains("fixed parameter") && log.contains("can be set only to that"),
            "{log}"
        );
        fmi2FreeFMUstate(a, &mut state);
        fmi2FreeFMUstate(b, &mut restored);
        fmi2FreeInstance(a);
        fmi2FreeInstance(b);
    }
}

#[test]
fn real_rotor_model_files_run_in_the_fmu() {
    // a segmented model file and a ROSS saved rotor, given as model_file
    let callbacks = callbacks();
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    for file in [
        "examples/models/stepped_compressor.toml",
        "tests/data/ross/stepped_hollow.toml",
    ] {
        let path = std::ffi::CString::new(root.join(file).to_str().unwrap()).unwrap();
        let c = instantiate(&callbacks);
        // SAFETY: live instance, valid arrays and strings
        unsafe {
            assert_eq!(
                fmi2SetString(c, [vr::MODEL_FILE].as_ptr(), 1, [path.as_ptr()].as_ptr()),
                OK
            );
            let speed = 300.0;
            assert_eq!(fmi2SetReal(c, [vr::SPEED].as_ptr(), 1, &speed), OK);
            assert_eq!(fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0), OK);
            assert_eq!(fmi2EnterInitializationMode(c), OK);
            assert_eq!(fmi2ExitInitializationMode(c), OK, "{file}: {}", last_log());
            for k in 0..20 {
                assert_eq!(
                    fmi2DoStep(c, k as f64 * 1e-3, 1e-3, 1),
                    OK,
                    "{file}: {}",
                    last_log()
                );
            }
            let mut v = [f64::NAN; 3];
            let refs = [vr::DISK_V, vr::BEARING1_FV, vr::ANGLE];
            assert_eq!(fmi2GetReal(c, refs.as_ptr(), 3, v.as_mut_ptr()), OK);
            assert!(v.iter().all(|x| x.is_finite()), "{file}: {v:?}");
            assert!((v[2] - 300.0 * 0.02).abs() < 1e-9, "{file}: angle {}", v[2]);
            // gravity is on by default: the first bearing carries part of the weight
            assert!(v[1].abs() > 1.0, "{file}: bearing force {}", v[1]);
            fmi2FreeInstance(c);
        }
    }
}

#[test]
fn a_relative_model_file_cannot_leave_resources_and_huge_numbers_read_well() {
    let callbacks = callbacks();
    let c = instantiate(&callbacks);
    let escape = c"../../../../etc/passwd";
    // SAFETY: live instance, valid arrays and strings
    unsafe {
        assert_eq!(
            fmi2SetString(c, [vr::MODEL_FILE].as_ptr(), 1, [escape.as_ptr()].as_ptr()),
            OK
        );
        assert_eq!(fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0), OK);
        assert_eq!(fmi2EnterInitializationMode(c), OK);
        LOG.with(|l| l.borrow_mut().clear());
        assert_eq!(fmi2ExitInitializationMode(c), ERROR);
        let log = LOG.with(|l| l.borrow().join("\n"));
        assert!(log.contains("resources/") && log.contains(".."), "{log}");
        assert!(!log.contains("root:"), "the file's content leaked: {log}");
        fmi2FreeInstance(c);
        let c = instantiate(&callbacks);
        let huge = 1e300;
        assert_eq!(fmi2SetReal(c, [vr::CRACK1_DEPTH].as_ptr(), 1, &huge), ERROR);
        let log = last_log();
        assert!(log.contains("1e300") && log.len() < 300, "{log}");
        fmi2FreeInstance(c);
    }
}

/// A model file with an absurd modulus (E = 1e308 on one of the stepped compressor's
/// materials, which once kept `modal` busy for a minute) is refused at initialisation with the
/// field and the bound, not with a message about the shaft's supports.
#[test]
fn a_model_file_out_of_physical_range_is_refused_by_name() {
    let callbacks = callbacks();
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    let text = std::fs::read_to_string(root.join("examples/models/stepped_compressor.toml"))
        .unwrap()
        .replacen("youngs_modulus_pa = 1.1e11", "youngs_modulus_pa = 1e308", 1);
    let path = std::env::temp_dir().join(format!("rc-fmu-range-{}.toml", std::process::id()));
    std::fs::write(&path, text).unwrap();
    let name = std::ffi::CString::new(path.to_str().unwrap()).unwrap();
    let c = instantiate(&callbacks);
    // SAFETY: live instance, valid arrays and strings
    unsafe {
        assert_eq!(
            fmi2SetString(c, [vr::MODEL_FILE].as_ptr(), 1, [name.as_ptr()].as_ptr()),
            OK
        );
        assert_eq!(fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0), OK);
        assert_eq!(fmi2EnterInitializationMode(c), OK);
        LOG.with(|l| l.borrow_mut().clear());
        assert_eq!(fmi2ExitInitializationMode(c), ERROR);
        let log = LOG.with(|l| l.borrow().join("\n"));
        assert!(
            log.contains("youngs_modulus_pa") && log.contains("1e308") && log.contains("1e17"),
            "{log}"
        );
        assert!(!log.contains("supports the shaft"), "{log}");
        fmi2FreeInstance(c);
    }
    std::fs::remove_file(&path).ok();
}
