//! The FMI 3.0 entry points walked through every state this FMU reaches, as
//! `calling_sequence.rs` does for FMI 2.0: where the table ([`rotorcrack_fmu::calls`]) allows
//! the call it is not refused (and a function this FMU does not provide answers fmi3Error
//! naming itself); where it does not, the answer is fmi3Error with a message naming the FMI 3.0
//! function (never an FMI 2.0 name); nothing crashes. Then: the same model driven through both
//! ABIs gives the same outputs bit for bit.

use std::cell::RefCell;
use std::ffi::{CStr, CString, c_char, c_int, c_void};

use rotorcrack_fmu::calling_sequence::Mode;
use rotorcrack_fmu::calling_sequence::{ALL_MODES, Call};
use rotorcrack_fmu::ffi::*;
use rotorcrack_fmu::model_description;
use rotorcrack_fmu::variables::vr;

const OK: c_int = 0;
const DISCARD: c_int = 2;
const ERROR: c_int = 3;

thread_local! {
    static LOG: RefCell<Vec<String>> = const { RefCell::new(Vec::new()) };
}

unsafe extern "C" fn log3(
    _env: *mut c_void,
    status: c_int,
    _category: *const c_char,
    message: *const c_char,
) {
    // SAFETY: the FMU passes a NUL-terminated message
    let text = unsafe { CStr::from_ptr(message) }.to_string_lossy();
    LOG.with(|l| l.borrow_mut().push(format!("[{status}] {text}")));
}

fn last_log() -> String {
    LOG.with(|l| l.borrow().last().cloned().unwrap_or_default())
}

fn instantiate() -> *mut c_void {
    let token = CString::new(model_description::instantiation_token()).unwrap();
    // SAFETY: valid strings; the logger is a plain function
    let c = unsafe {
        fmi3InstantiateCoSimulation(
            c"table3".as_ptr(),
            token.as_ptr(),
            std::ptr::null(),
            false,
            false,
            false,
            false,
            std::ptr::null(),
            0,
            std::ptr::null_mut(),
            Some(log3),
            std::ptr::null(),
        )
    };
    assert!(!c.is_null(), "instantiate: {}", last_log());
    c
}

fn step(c: *mut c_void, t: f64, h: f64) -> c_int {
    let (mut a, mut b, mut e, mut last) = (true, true, true, f64::NAN);
    // SAFETY: live instance, valid out-pointers
    let s = unsafe { fmi3DoStep(c, t, h, true, &mut a, &mut b, &mut e, &mut last) };
    if s == OK {
        assert!(!a && !b && !e);
        assert_eq!(last, t + h);
    }
    s
}

fn in_mode(mode: Mode) -> Option<*mut c_void> {
    let c = instantiate();
    // SAFETY: live instance, valid arguments
    unsafe {
        let start = |c| {
            assert_eq!(
                fmi3EnterInitializationMode(c, false, 0.0, 0.0, false, 0.0),
                OK
            )
        };
        match mode {
            Mode::Instantiated => {}
            Mode::Initialization => start(c),
            Mode::StepComplete | Mode::Terminated | Mode::StepFailed => {
                start(c);
                assert_eq!(fmi3ExitInitializationMode(c), OK, "{}", last_log());
                if mode == Mode::Terminated {
                    assert_eq!(fmi3Terminate(c), OK);
                }
                if mode == Mode::StepFailed {
                    let speed = 1e200; // the unbalance force overflows: Discard
                    assert_eq!(fmi3SetFloat64(c, &vr::SPEED, 1, &speed, 1), OK);
                    assert_eq!(step(c, 0.0, 1e-3), DISCARD, "{}", last_log());
                }
            }
            Mode::Error => assert_eq!(step(c, 0.0, 1e-3), ERROR),
            Mode::Fatal => {
                fmi3FreeInstance(c);
                return None;
            }
        }
    }
    Some(c)
}

type Entry = (&'static str, Call, fn(*mut c_void) -> c_int);

/// Every FMI 3.0 function that acts on an instance, with valid arguments.
fn entries() -> Vec<Entry> {
    // SAFETY (every closure): `c` is a live instance and each array is valid for its length
    vec![
        ("fmi3SetDebugLogging", Call::SetDebugLogging, |c| unsafe {
            fmi3SetDebugLogging(c, true, 0, std::ptr::null())
        }),
        (
            "fmi3EnterInitializationMode",
            Call::EnterInitializationMode,
            |c| unsafe { fmi3EnterInitializationMode(c, false, 0.0, 0.0, false, 0.0) },
        ),
        (
            "fmi3ExitInitializationMode",
            Call::ExitInitializationMode,
            |c| unsafe { fmi3ExitInitializationMode(c) },
        ),
        ("fmi3Terminate", Call::Terminate, |c| unsafe {
            fmi3Terminate(c)
        }),
        ("fmi3Reset", Call::Reset, |c| unsafe { fmi3Reset(c) }),
        ("fmi3GetFloat64", Call::GetReal, |c| unsafe {
            let mut v = [0.0];
            fmi3GetFloat64(c, [vr::CRACK1_DEPTH].as_ptr(), 1, v.as_mut_ptr(), 1)
        }),
        ("fmi3SetFloat64", Call::SetReal, |c| unsafe {
            fmi3SetFloat64(c, [vr::SPEED].as_ptr(), 1, [10.0].as_ptr(), 1)
        }),
        ("fmi3GetBoolean", Call::GetBoolean, |c| unsafe {
            let mut v = [false];
            fmi3GetBoolean(c, [vr::GRAVITY].as_ptr(), 1, v.as_mut_ptr(), 1)
        }),
        ("fmi3SetBoolean", Call::SetBoolean, |c| unsafe {
            fmi3SetBoolean(c, [vr::GRAVITY].as_ptr(), 0, [true].as_ptr(), 0)
        }),
        ("fmi3GetString", Call::GetString, |c| unsafe {
            let mut v = [std::ptr::null::<c_char>()];
            fmi3GetString(c, [vr::MODEL_FILE].as_ptr(), 1, v.as_mut_ptr(), 1)
        }),
        ("fmi3SetString", Call::SetString, |c| unsafe {
            fmi3SetString(c, [vr::MODEL_FILE].as_ptr(), 0, [c"".as_ptr()].as_ptr(), 0)
        }),
        ("fmi3GetInt32", Call::GetInteger, |c| unsafe {
            fmi3GetInt32(c, std::ptr::null(), 0, std::ptr::null_mut(), 0)
        }),
        ("fmi3SetUInt64", Call::SetInteger, |c| unsafe {
            fmi3SetUInt64(c, std::ptr::null(), 0, std::ptr::null(), 0)
        }),
        ("fmi3GetFMUState", Call::GetFmuState, |c| unsafe {
            let mut s: *mut c_void = std::ptr::null_mut();
            let got = fmi3GetFMUState(c, &mut s);
            if got == OK {
                assert_eq!(fmi3FreeFMUState(c, &mut s), OK);
            }
            got
        }),
        ("fmi3SetFMUState", Call::SetFmuState, |c| unsafe {
            let mut s: *mut c_void = std::ptr::null_mut();
            let got = fmi3GetFMUState(c, &mut s);
            if got != OK {
                return got;
            }
            let set = fmi3SetFMUState(c, s);
            fmi3FreeFMUState(c, &mut s);
            set
        }),
        (
            "fmi3SerializeFMUState",
            Call::SerializeFmuState,
            |c| unsafe {
                let mut s: *mut c_void = std::ptr::null_mut();
                let got = fmi3GetFMUState(c, &mut s);
                if got != OK {
                    return got;
                }
                let mut size = 0;
                assert_eq!(fmi3SerializedFMUStateSize(c, s, &mut size), OK);
                let mut bytes = vec![0u8; size];
                let out = fmi3SerializeFMUState(c, s, bytes.as_mut_ptr(), size);
                let mut back: *mut c_void = std::ptr::null_mut();
                assert_eq!(
                    fmi3DeserializeFMUState(c, bytes.as_ptr(), size, &mut back),
                    OK
                );
                fmi3FreeFMUState(c, &mut back);
                fmi3FreeFMUState(c, &mut s);
                out
            },
        ),
        ("fmi3DoStep", Call::DoStep, |c| step(c, 0.0, 1e-3)),
        ("fmi3EnterEventMode", Call::NotProvided, |c| unsafe {
            fmi3EnterEventMode(c)
        }),
        ("fmi3EnterStepMode", Call::NotProvided, |c| unsafe {
            fmi3EnterStepMode(c)
        }),
        (
            "fmi3EnterConfigurationMode",
            Call::NotProvided,
            |c| unsafe { fmi3EnterConfigurationMode(c) },
        ),
        ("fmi3GetClock", Call::NotProvided, |c| unsafe {
            fmi3GetClock(c, std::ptr::null(), 0, std::ptr::null_mut())
        }),
        (
            "fmi3GetDirectionalDerivative",
            Call::NotProvided,
            |c| unsafe {
                fmi3GetDirectionalDerivative(
                    c,
                    std::ptr::null(),
                    0,
                    std::ptr::null(),
                    0,
                    std::ptr::null(),
                    0,
                    std::ptr::null_mut(),
                    0,
                )
            },
        ),
        ("fmi3GetOutputDerivatives", Call::NotProvided, |c| unsafe {
            fmi3GetOutputDerivatives(
                c,
                std::ptr::null(),
                0,
                std::ptr::null(),
                std::ptr::null_mut(),
                0,
            )
        }),
        ("fmi3UpdateDiscreteStates", Call::NotProvided, |c| unsafe {
            let (mut a, mut b, mut d, mut e, mut f, mut g) =
                (false, false, false, false, false, 0.0);
            fmi3UpdateDiscreteStates(c, &mut a, &mut b, &mut d, &mut e, &mut f, &mut g)
        }),
        (
            "fmi3GetNumberOfContinuousStates",
            Call::NotProvided,
            |c| unsafe {
                let mut n = 0;
                fmi3GetNumberOfContinuousStates(c, &mut n)
            },
        ),
        ("fmi3SetTime", Call::NotProvided, |c| unsafe {
            fmi3SetTime(c, 0.0)
        }),
    ]
}

#[test]
fn every_fmi3_function_in_every_state_follows_the_table() {
    let mut checked = 0;
    for mode in ALL_MODES {
        for (name, call, invoke) in entries() {
            let Some(c) = in_mode(mode) else { continue };
            LOG.with(|l| l.borrow_mut().clear());
            let status = invoke(c);
            let log = LOG.with(|l| l.borrow().join("\n"));
            assert!(
                !log.contains("fmi2"),
                "{name} in {mode:?} speaks FMI 2.0: {log}"
            );
            let refused = log.contains("not allowed in the") || log.contains(" refused: ");
            if call == Call::NotProvided {
                assert_eq!(status, ERROR, "{name} in {mode:?}: {log}");
                assert!(log.contains(name), "{name}: {log}");
            } else if call.allowed_in(mode) {
                assert!(!refused, "{name} in {mode:?} allowed but refused: {log}");
                assert!(
                    status == OK || status == DISCARD || (status == ERROR && !log.is_empty()),
                    "{name} in {mode:?}: status {status}: {log}"
                );
            } else {
                assert_eq!(status, ERROR, "{name} in {mode:?}: {log}");
                assert!(refused && log.contains(name), "{name} in {mode:?}: {log}");
            }
            // SAFETY: live instance; freeing is allowed in every state
            unsafe { fmi3FreeInstance(c) };
            checked += 1;
        }
    }
    assert_eq!(checked, entries().len() * (ALL_MODES.len() - 1));
}

#[test]
fn the_same_model_through_both_abis_gives_the_same_outputs_bit_for_bit() {
    let refs = [
        vr::DISK_V,
        vr::DISK_W,
        vr::BEARING1_FV,
        vr::CRACK1_OPENING,
        vr::PROBE_V[1],
    ];
    let params = [
        (vr::CRACK1_DEPTH, 0.45),
        (vr::UNBALANCE, 2e-4),
        (vr::SPEED, 280.0),
    ];
    // FMI 3.0
    let c3 = instantiate();
    let mut out3 = Vec::new();
    // SAFETY: live instance, valid arrays
    unsafe {
        for (r, v) in params {
            assert_eq!(fmi3SetFloat64(c3, &r, 1, &v, 1), OK);
        }
        assert_eq!(
            fmi3EnterInitializationMode(c3, false, 0.0, 0.0, true, 1.0),
            OK
        );
        assert_eq!(fmi3ExitInitializationMode(c3), OK);
        for k in 0..60 {
            assert_eq!(step(c3, k as f64 * 2e-3, 2e-3), OK, "{}", last_log());
            let mut v = [0.0; 5];
            assert_eq!(fmi3GetFloat64(c3, refs.as_ptr(), 5, v.as_mut_ptr(), 5), OK);
            out3.push(v.map(f64::to_bits));
        }
        fmi3FreeInstance(c3);
    }
    // FMI 2.0, through the same library
    #[repr(C)]
    struct Callbacks {
        logger: *const c_void,
        allocate: *const c_void,
        free: *const c_void,
        step_finished: *const c_void,
        env: *mut c_void,
    }
    let callbacks = Callbacks {
        logger: std::ptr::null(),
        allocate: std::ptr::null(),
        free: std::ptr::null(),
        step_finished: std::ptr::null(),
        env: std::ptr::null_mut(),
    };
    let guid = CString::new(model_description::guid()).unwrap();
    let mut out2 = Vec::new();
    // SAFETY: valid strings and callbacks (no logger), live instance, valid arrays
    unsafe {
        let c2 = fmi2Instantiate(
            c"abi2".as_ptr(),
            1,
            guid.as_ptr(),
            std::ptr::null(),
            &callbacks as *const Callbacks as *const _,
            0,
            0,
        );
        assert!(!c2.is_null());
        for (r, v) in params {
            assert_eq!(fmi2SetReal(c2, &r, 1, &v), OK);
        }
        assert_eq!(fmi2SetupExperiment(c2, 0, 0.0, 0.0, 1, 1.0), OK);
        assert_eq!(fmi2EnterInitializationMode(c2), OK);
        assert_eq!(fmi2ExitInitializationMode(c2), OK);
        for k in 0..60 {
            assert_eq!(fmi2DoStep(c2, k as f64 * 2e-3, 2e-3, 1), OK);
            let mut v = [0.0; 5];
            assert_eq!(fmi2GetReal(c2, refs.as_ptr(), 5, v.as_mut_ptr()), OK);
            out2.push(v.map(f64::to_bits));
        }
        fmi2FreeInstance(c2);
    }
    assert_eq!(out3, out2);
    // the comparison is not vacuous: the crack breathes and the disk moves
    let opening: Vec<u64> = out3.iter().map(|r| r[3]).collect();
    assert!(opening.iter().any(|&b| b != opening[0]));
}
