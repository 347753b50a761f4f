//! The FMI 2.0 Co-Simulation C API (`fmi2Functions.h`), exported unmangled: a thin layer that
//! turns C arguments into calls of [`crate::instance::Instance`] through the shared wrapper
//! ([`super`]).
//!
//! # Safety contract of the entry points
//!
//! Every entry point is `unsafe extern "C"`. The master passes a component returned by
//! fmi2Instantiate (anything else is refused by the registry) and arrays valid for the lengths
//! it gives, as the standard requires; NULL arrays with a nonzero length and NULL out-pointers
//! are refused with fmi2Error.

#![allow(non_snake_case)]

use std::ffi::{c_char, c_int, c_void};
use std::panic::{AssertUnwindSafe, catch_unwind};
use std::path::PathBuf;

use super::{
    Component, LogSink, Logger, Logger2, deserialize, done, free_instance, free_state, get_arrays,
    get_state, get_strings, none_of, quiet_panics, register_instance, serialize, serialized_size,
    set_arrays, set_debug_logging, set_state, set_strings, slice, text, with_instance, write_out,
};
use crate::calling_sequence::Mode;
use crate::calling_sequence::{Abi, Call};
use crate::instance::Instance;
use crate::model_description;
use crate::status::{Failure, Status};

const CO_SIMULATION: c_int = 1;
const LAST_SUCCESSFUL_TIME: c_int = 2;
const TERMINATED: c_int = 3;

/// An FMI 2.0 entry point on the live component `c` (see [`with_instance`]).
fn with_component(
    c: *mut c_void,
    call: Call,
    f: impl FnOnce(&mut Component) -> Result<Status, Failure>,
) -> c_int {
    with_instance(c, Abi::Fmi2, call, call.name(), f)
}

/// `fmi2CallbackFunctions` (all fields are part of the C layout; the memory and step-finished
/// callbacks are not used: `canNotUseMemoryManagementFunctions="true"`, synchronous steps).
#[repr(C)]
#[allow(dead_code)]
pub struct CallbackFunctions {
    logger: Option<Logger2>,
    allocate_memory: Option<unsafe extern "C" fn(usize, usize) -> *mut c_void>,
    free_memory: Option<unsafe extern "C" fn(*mut c_void)>,
    step_finished: Option<unsafe extern "C" fn(*mut c_void, c_int)>,
    component_environment: *mut c_void,
}

/// `file:///dir/` or `file:/dir` (percent-encoded) to a path; on Windows `file:///C:/dir/` is
/// `C:/dir/` and `file://server/share/dir` the UNC path `//server/share/dir`.
fn resource_path(uri: &str) -> Option<PathBuf> {
    resource_path_on(uri, cfg!(windows))
}

/// [`resource_path`] as on Windows (`windows`) or on Unix.
fn resource_path_on(uri: &str, windows: bool) -> Option<PathBuf> {
    let text = resource_text(uri)?;
    if windows {
        let b = text.as_bytes();
        // RFC 8089 appendix E.2: a drive letter after the authority's empty host
        if b.len() >= 3 && b[0] == b'/' && b[1].is_ascii_alphabetic() && b[2] == b':' {
            return Some(PathBuf::from(&text[1..]));
        }
        if !text.starts_with('/') && !text.is_empty() {
            return Some(PathBuf::from(format!("//{text}")));
        }
    }
    Some(PathBuf::from(text))
}

/// The percent-decoded path text of a `file:` URI (host `localhost` dropped).
fn resource_text(uri: &str) -> Option<String> {
    let rest = uri
        .strip_prefix("file://")
        .or_else(|| uri.strip_prefix("file:"))?;
    // file://localhost/path or file:///path
    let rest = rest.strip_prefix("localhost").unwrap_or(rest);
    let bytes = rest.as_bytes();
    let mut out = Vec::with_capacity(bytes.len());
    let mut i = 0;
    while i < bytes.len() {
        if bytes[i] == b'%'
            && i + 2 < bytes.len()
            && let Ok(v) = u8::from_str_radix(std::str::from_utf8(&bytes[i + 1..i + 3]).ok()?, 16)
        {
            out.push(v);
            i += 3;
        } else {
            out.push(bytes[i]);
            i += 1;
        }
    }
    String::from_utf8(out).ok()
}

/// `fmi2GetTypesPlatform`.
#[unsafe(no_mangle)]
pub extern "C" fn fmi2GetTypesPlatform() -> *const c_char {
    c"default".as_ptr()
}

/// `fmi2GetVersion`.
#[unsafe(no_mangle)]
pub extern "C" fn fmi2GetVersion() -> *const c_char {
    c"2.0".as_ptr()
}

/// `fmi2Instantiate`: a new instance, or NULL with the reason logged.
///
/// # Safety
/// `functions` is NULL or points to callbacks that outlive the instance; the strings are NULL
/// or NUL-terminated.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2Instantiate(
    instance_name: *const c_char,
    fmu_type: c_int,
    guid: *const c_char,
    resource_location: *const c_char,
    functions: *const CallbackFunctions,
    _visible: c_int,
    logging_on: c_int,
) -> *mut c_void {
    quiet_panics();
    let made = catch_unwind(AssertUnwindSafe(|| {
        if functions.is_null() {
            return std::ptr::null_mut();
        }
        // SAFETY: non-null; the master owns the callback struct for the instance's lifetime
        let f = unsafe { &*functions };
        // SAFETY: NULL or NUL-terminated (the master's obligation)
        let name = unsafe { text(instance_name, "instanceName") }
            .unwrap_or("")
            .to_string();
        let sink = LogSink::new(
            f.logger.map(Logger::Fmi2),
            f.component_environment,
            logging_on != 0,
            &name,
        );
        let refuse = |sink: &LogSink, why: String| {
            sink.write(Status::Error, "logStatusError", &why);
            std::ptr::null_mut()
        };
        if instance_name.is_null() {
            return refuse(&sink, "fmi2Instantiate: instanceName is NULL".into());
        }
        if fmu_type != CO_SIMULATION {
            return refuse(
                &sink,
                format!(
                    "fmi2Instantiate: RotorCrack is a co-simulation FMU only (fmuType {fmu_type})"
                ),
            );
        }
        let expected = model_description::guid();
        // SAFETY: as for the name
        match unsafe { text(guid, "fmuGUID") } {
            Ok(g) if g == expected => {}
            Ok(g) => {
                return refuse(
                    &sink,
                    format!("fmi2Instantiate: GUID {g} does not match this binary ({expected})"),
                );
            }
            Err(e) => return refuse(&sink, format!("fmi2Instantiate: {}", e.message)),
        }
        let resources = if resource_location.is_null() {
            None
        } else {
            // SAFETY: as for the name
            match unsafe { text(resource_location, "fmuResourceLocation") } {
                Ok(uri) => resource_path(uri),
                Err(e) => return refuse(&sink, format!("fmi2Instantiate: {}", e.message)),
            }
        };
        let comp = Component::new(Instance::new(&name, resources, Abi::Fmi2), Abi::Fmi2, sink);
        comp.log(
            Status::Ok,
            "logEvents",
            &format!("instantiated {name} (GUID {expected})"),
        );
        register_instance(comp)
    }));
    made.unwrap_or(std::ptr::null_mut())
}

/// `fmi2FreeInstance`: in any state; NULL, foreign and freed handles are ignored.
///
/// # Safety
/// `c` is NULL or a value returned by fmi2Instantiate.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2FreeInstance(c: *mut c_void) {
    free_instance(c, Abi::Fmi2);
}

/// `fmi2SetDebugLogging`.
///
/// # Safety
/// The handle is one `fmi2Instantiate` returned and arrays are valid for the lengths given: the
/// [safety contract](self#safety-contract-of-the-entry-points) of every entry point.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SetDebugLogging(
    c: *mut c_void,
    logging_on: c_int,
    n: usize,
    categories: *const *const c_char,
) -> c_int {
    with_component(c, Call::SetDebugLogging, |comp| {
        // SAFETY: forwarded from the master
        unsafe { set_debug_logging(comp, logging_on != 0, n, categories) }
    })
}

/// `fmi2SetupExperiment`.
///
/// # Safety
/// The handle is one `fmi2Instantiate` returned and arrays are valid for the lengths given: the
/// [safety contract](self#safety-contract-of-the-entry-points) of every entry point.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SetupExperiment(
    c: *mut c_void,
    _tolerance_defined: c_int,
    _tolerance: f64,
    start_time: f64,
    stop_time_defined: c_int,
    stop_time: f64,
) -> c_int {
    with_component(c, Call::SetupExperiment, |comp| {
        done(
            comp.instance
                .setup_experiment(start_time, (stop_time_defined != 0).then_some(stop_time)),
        )
    })
}

/// `fmi2EnterInitializationMode`.
///
/// # Safety
/// The handle is one `fmi2Instantiate` returned and arrays are valid for the lengths given: the
/// [safety contract](self#safety-contract-of-the-entry-points) of every entry point.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2EnterInitializationMode(c: *mut c_void) -> c_int {
    with_component(c, Call::EnterInitializationMode, |comp| {
        done(comp.instance.enter_initialization())
    })
}

/// `fmi2ExitInitializationMode`.
///
/// # Safety
/// The handle is one `fmi2Instantiate` returned and arrays are valid for the lengths given: the
/// [safety contract](self#safety-contract-of-the-entry-points) of every entry point.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2ExitInitializationMode(c: *mut c_void) -> c_int {
    with_component(c, Call::ExitInitializationMode, |comp| {
        done(comp.instance.exit_initialization())
    })
}

/// `fmi2Terminate`.
///
/// # Safety
/// The handle is one `fmi2Instantiate` returned and arrays are valid for the lengths given: the
/// [safety contract](self#safety-contract-of-the-entry-points) of every entry point.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2Terminate(c: *mut c_void) -> c_int {
    with_component(c, Call::Terminate, |comp| done(comp.instance.terminate()))
}

/// `fmi2Reset`.
///
/// # Safety
/// The handle is one `fmi2Instantiate` returned and arrays are valid for the lengths given: the
/// [safety contract](self#safety-contract-of-the-entry-points) of every entry point.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2Reset(c: *mut c_void) -> c_int {
    with_component(c, Call::Reset, |comp| {
        comp.instance.reset();
        comp.log(Status::Ok, "logEvents", "reset to the start values");
        Ok(Status::Ok)
    })
}

/// `fmi2GetReal`.
///
/// # Safety
/// The handle is one `fmi2Instantiate` returned and arrays are valid for the lengths given: the
/// [safety contract](self#safety-contract-of-the-entry-points) of every entry point.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetReal(
    c: *mut c_void,
    vr: *const u32,
    nvr: usize,
    value: *mut f64,
) -> c_int {
    with_component(c, Call::GetReal, |comp| {
        // SAFETY: arrays of `nvr` elements (the master's obligation)
        let (vrs, out) = unsafe { get_arrays(vr, nvr, value) }?;
        done(comp.instance.get_reals(vrs, out))
    })
}

/// `fmi2GetInteger`.
///
/// # Safety
/// The handle is one `fmi2Instantiate` returned and arrays are valid for the lengths given: the
/// [safety contract](self#safety-contract-of-the-entry-points) of every entry point.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetInteger(
    c: *mut c_void,
    vr: *const u32,
    nvr: usize,
    value: *mut c_int,
) -> c_int {
    with_component(c, Call::GetInteger, |_| {
        // SAFETY: arrays of `nvr` elements (the master's obligation)
        let (vrs, _) = unsafe { get_arrays(vr, nvr, value) }?;
        none_of("Integer", vrs)
    })
}

/// `fmi2GetBoolean`.
///
/// # Safety
/// The handle is one `fmi2Instantiate` returned and arrays are valid for the lengths given: the
/// [safety contract](self#safety-contract-of-the-entry-points) of every entry point.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetBoolean(
    c: *mut c_void,
    vr: *const u32,
    nvr: usize,
    value: *mut c_int,
) -> c_int {
    with_component(c, Call::GetBoolean, |comp| {
        // SAFETY: arrays of `nvr` elements (the master's obligation)
        let (vrs, out) = unsafe { get_arrays(vr, nvr, value) }?;
        for (v, o) in vrs.iter().zip(out.iter_mut()) {
            *o = comp.instance.get_boolean(*v)? as c_int;
        }
        Ok(Status::Ok)
    })
}

/// `fmi2GetString`: the strings stay valid until the next call on the instance.
///
/// # Safety
/// The handle is one `fmi2Instantiate` returned and arrays are valid for the lengths given: the
/// [safety contract](self#safety-contract-of-the-entry-points) of every entry point.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetString(
    c: *mut c_void,
    vr: *const u32,
    nvr: usize,
    value: *mut *const c_char,
) -> c_int {
    with_component(c, Call::GetString, |comp| {
        // SAFETY: arrays of `nvr` elements (the master's obligation)
        let (vrs, out) = unsafe { get_arrays(vr, nvr, value) }?;
        get_strings(comp, vrs, out)
    })
}

/// `fmi2SetReal`.
///
/// # Safety
/// The handle is one `fmi2Instantiate` returned and arrays are valid for the lengths given: the
/// [safety contract](self#safety-contract-of-the-entry-points) of every entry point.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SetReal(
    c: *mut c_void,
    vr: *const u32,
    nvr: usize,
    value: *const f64,
) -> c_int {
    with_component(c, Call::SetReal, |comp| {
        // SAFETY: arrays of `nvr` elements (the master's obligation)
        let (vrs, vals) = unsafe { set_arrays(vr, nvr, value) }?;
        for (v, x) in vrs.iter().zip(vals) {
            comp.instance.set_real(*v, *x)?;
        }
        Ok(Status::Ok)
    })
}

/// `fmi2SetInteger`.
///
/// # Safety
/// The handle is one `fmi2Instantiate` returned and arrays are valid for the lengths given: the
/// [safety contract](self#safety-contract-of-the-entry-points) of every entry point.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SetInteger(
    c: *mut c_void,
    vr: *const u32,
    nvr: usize,
    value: *const c_int,
) -> c_int {
    with_component(c, Call::SetInteger, |_| {
        // SAFETY: arrays of `nvr` elements (the master's obligation)
        let (vrs, _) = unsafe { set_arrays(vr, nvr, value) }?;
        none_of("Integer", vrs)
    })
}

/// `fmi2SetBoolean`.
///
/// # Safety
/// The handle is one `fmi2Instantiate` returned and arrays are valid for the lengths given: the
/// [safety contract](self#safety-contract-of-the-entry-points) of every entry point.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SetBoolean(
    c: *mut c_void,
    vr: *const u32,
    nvr: usize,
    value: *const c_int,
) -> c_int {
    with_component(c, Call::SetBoolean, |comp| {
        // SAFETY: arrays of `nvr` elements (the master's obligation)
        let (vrs, vals) = unsafe { set_arrays(vr, nvr, value) }?;
        for (v, x) in vrs.iter().zip(vals) {
            comp.instance.set_boolean(*v, *x != 0)?;
        }
        Ok(Status::Ok)
    })
}

/// `fmi2SetString`.
///
/// # Safety
/// The handle is one `fmi2Instantiate` returned and arrays are valid for the lengths given: the
/// [safety contract](self#safety-contract-of-the-entry-points) of every entry point.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SetString(
    c: *mut c_void,
    vr: *const u32,
    nvr: usize,
    value: *const *const c_char,
) -> c_int {
    with_component(c, Call::SetString, |comp| {
        // SAFETY: arrays of `nvr` elements; each value a NUL-terminated string (the master's
        // obligation)
        unsafe {
            let (vrs, vals) = set_arrays(vr, nvr, value)?;
            set_strings(comp, vrs, vals)
        }
    })
}

/// `fmi2GetFMUstate`: a new state when `*state` is NULL, else the given one overwritten.
///
/// # Safety
/// The [safety contract](self#safety-contract-of-the-entry-points) of every entry point; `state` is valid for a read and a write.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetFMUstate(c: *mut c_void, state: *mut *mut c_void) -> c_int {
    // SAFETY: forwarded from the master
    with_component(c, Call::GetFmuState, |comp| unsafe {
        get_state(comp, state)
    })
}

/// `fmi2SetFMUstate`.
///
/// # Safety
/// The handle is one `fmi2Instantiate` returned and arrays are valid for the lengths given: the
/// [safety contract](self#safety-contract-of-the-entry-points) of every entry point.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SetFMUstate(c: *mut c_void, state: *mut c_void) -> c_int {
    with_component(c, Call::SetFmuState, |comp| set_state(comp, state))
}

/// `fmi2FreeFMUstate`: a NULL `*state` is a no-op.
///
/// # Safety
/// The [safety contract](self#safety-contract-of-the-entry-points) of every entry point; `state` is valid for a read and a write.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2FreeFMUstate(c: *mut c_void, state: *mut *mut c_void) -> c_int {
    // SAFETY: forwarded from the master
    with_component(c, Call::FreeFmuState, |comp| unsafe {
        free_state(comp, state)
    })
}

/// `fmi2SerializedFMUstateSize`.
///
/// # Safety
/// The handle is one `fmi2Instantiate` returned and arrays are valid for the lengths given: the
/// [safety contract](self#safety-contract-of-the-entry-points) of every entry point.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SerializedFMUstateSize(
    c: *mut c_void,
    state: *mut c_void,
    size: *mut usize,
) -> c_int {
    with_component(c, Call::SerializedFmuStateSize, |comp| {
        // SAFETY: forwarded from the master
        unsafe { serialized_size(comp, state, size) }
    })
}

/// `fmi2SerializeFMUstate`: the bytes, padded with spaces to `size`.
///
/// # Safety
/// The [safety contract](self#safety-contract-of-the-entry-points) of every entry point; `bytes` is valid for `size` bytes.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SerializeFMUstate(
    c: *mut c_void,
    state: *mut c_void,
    bytes: *mut c_char,
    size: usize,
) -> c_int {
    with_component(c, Call::SerializeFmuState, |comp| {
        // SAFETY: forwarded from the master
        unsafe { serialize(comp, state, bytes as *mut u8, size) }
    })
}

/// `fmi2DeSerializeFMUstate`: into `*state` when it is a state of this instance, else a new one.
///
/// # Safety
/// The [safety contract](self#safety-contract-of-the-entry-points) of every entry point; `bytes` holds `size` bytes, `state` is valid for a read
/// and a write.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2DeSerializeFMUstate(
    c: *mut c_void,
    bytes: *const c_char,
    size: usize,
    state: *mut *mut c_void,
) -> c_int {
    with_component(c, Call::DeSerializeFmuState, |comp| {
        // SAFETY: forwarded from the master
        unsafe { deserialize(comp, bytes as *const u8, size, state) }
    })
}

/// A function the FMU does not provide: allowed by the table, then `fmi2Error` with `why`.
fn not_provided(c: *mut c_void, call: Call, why: &'static str) -> c_int {
    with_component(c, call, |_| {
        Err(Failure::error(format!("{}: {why}", call.name())))
    })
}

/// `fmi2GetDirectionalDerivative`: not provided.
///
/// # Safety
/// The handle is one `fmi2Instantiate` returned and arrays are valid for the lengths given: the
/// [safety contract](self#safety-contract-of-the-entry-points) of every entry point.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetDirectionalDerivative(
    c: *mut c_void,
    _unknown: *const u32,
    _n_unknown: usize,
    _known: *const u32,
    _n_known: usize,
    _dv_known: *const f64,
    _dv_unknown: *mut f64,
) -> c_int {
    not_provided(
        c,
        Call::GetDirectionalDerivative,
        "RotorCrack provides no directional derivatives (providesDirectionalDerivative=\"false\")",
    )
}

/// `fmi2SetRealInputDerivatives`.
///
/// # Safety
/// The handle is one `fmi2Instantiate` returned and arrays are valid for the lengths given: the
/// [safety contract](self#safety-contract-of-the-entry-points) of every entry point.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SetRealInputDerivatives(
    c: *mut c_void,
    vr: *const u32,
    nvr: usize,
    order: *const c_int,
    value: *const f64,
) -> c_int {
    with_component(c, Call::SetRealInputDerivatives, |comp| {
        // SAFETY: arrays of `nvr` elements (the master's obligation)
        let (vrs, vals) = unsafe { set_arrays(vr, nvr, value) }?;
        // SAFETY: as above
        let orders = unsafe { slice(order, nvr, "order") }?;
        for ((v, o), x) in vrs.iter().zip(orders).zip(vals) {
            comp.instance.set_input_derivative(*v, *o, *x)?;
        }
        Ok(Status::Ok)
    })
}

/// `fmi2GetRealOutputDerivatives`: not provided.
///
/// # Safety
/// The handle is one `fmi2Instantiate` returned and arrays are valid for the lengths given: the
/// [safety contract](self#safety-contract-of-the-entry-points) of every entry point.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetRealOutputDerivatives(
    c: *mut c_void,
    _vr: *const u32,
    _nvr: usize,
    _order: *const c_int,
    _value: *mut f64,
) -> c_int {
    not_provided(
        c,
        Call::GetRealOutputDerivatives,
        "RotorCrack provides no output derivatives (maxOutputDerivativeOrder=\"0\")",
    )
}

/// `fmi2DoStep`: synchronous; `fmi2Discard` (state of the step's start kept) when the step
/// cannot be completed.
///
/// # Safety
/// The handle is one `fmi2Instantiate` returned and arrays are valid for the lengths given: the
/// [safety contract](self#safety-contract-of-the-entry-points) of every entry point.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2DoStep(
    c: *mut c_void,
    current_communication_point: f64,
    communication_step_size: f64,
    _no_set_fmu_state_prior: c_int,
) -> c_int {
    with_component(c, Call::DoStep, |comp| {
        done(
            comp.instance
                .do_step(current_communication_point, communication_step_size),
        )
    })
}

/// `fmi2CancelStep`: never allowed (there is no step in progress).
///
/// # Safety
/// The handle is one `fmi2Instantiate` returned and arrays are valid for the lengths given: the
/// [safety contract](self#safety-contract-of-the-entry-points) of every entry point.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2CancelStep(c: *mut c_void) -> c_int {
    with_component(c, Call::CancelStep, |_| Ok(Status::Ok))
}

/// `fmi2GetStatus`: there is no pending step to report on.
///
/// # Safety
/// The handle is one `fmi2Instantiate` returned and arrays are valid for the lengths given: the
/// [safety contract](self#safety-contract-of-the-entry-points) of every entry point.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetStatus(c: *mut c_void, _kind: c_int, _value: *mut c_int) -> c_int {
    not_provided(
        c,
        Call::GetStatus,
        "there is no pending step to report on (fmi2DoStep is synchronous)",
    )
}

/// `fmi2GetRealStatus`: `fmi2LastSuccessfulTime`.
///
/// # Safety
/// The handle is one `fmi2Instantiate` returned and arrays are valid for the lengths given: the
/// [safety contract](self#safety-contract-of-the-entry-points) of every entry point.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetRealStatus(c: *mut c_void, kind: c_int, value: *mut f64) -> c_int {
    with_component(c, Call::GetRealStatus, |comp| {
        if kind != LAST_SUCCESSFUL_TIME {
            return Err(Failure::error(format!(
                "fmi2GetRealStatus: only fmi2LastSuccessfulTime ({LAST_SUCCESSFUL_TIME}) is a Real status, not {kind}"
            )));
        }
        // SAFETY: `value` is valid for a write when not NULL
        unsafe { write_out(value, comp.instance.time_s(), "fmi2GetRealStatus: value") }?;
        Ok(Status::Ok)
    })
}

/// `fmi2GetIntegerStatus`: FMI 2.0 defines none.
///
/// # Safety
/// The handle is one `fmi2Instantiate` returned and arrays are valid for the lengths given: the
/// [safety contract](self#safety-contract-of-the-entry-points) of every entry point.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetIntegerStatus(
    c: *mut c_void,
    _kind: c_int,
    _value: *mut c_int,
) -> c_int {
    not_provided(
        c,
        Call::GetIntegerStatus,
        "FMI 2.0 defines no Integer status",
    )
}

/// `fmi2GetBooleanStatus`: `fmi2Terminated` (the FMU never asks the master to stop).
///
/// # Safety
/// The handle is one `fmi2Instantiate` returned and arrays are valid for the lengths given: the
/// [safety contract](self#safety-contract-of-the-entry-points) of every entry point.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetBooleanStatus(
    c: *mut c_void,
    kind: c_int,
    value: *mut c_int,
) -> c_int {
    with_component(c, Call::GetBooleanStatus, |comp| {
        if kind != TERMINATED {
            return Err(Failure::error(format!(
                "fmi2GetBooleanStatus: only fmi2Terminated ({TERMINATED}) is a Boolean status, not {kind}"
            )));
        }
        let terminated = (comp.instance.mode() == Mode::Terminated) as c_int;
        // SAFETY: `value` is valid for a write when not NULL
        unsafe { write_out(value, terminated, "fmi2GetBooleanStatus: value") }?;
        Ok(Status::Ok)
    })
}

/// `fmi2GetStringStatus`: there is no pending step to describe.
///
/// # Safety
/// The handle is one `fmi2Instantiate` returned and arrays are valid for the lengths given: the
/// [safety contract](self#safety-contract-of-the-entry-points) of every entry point.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetStringStatus(
    c: *mut c_void,
    _kind: c_int,
    _value: *mut *const c_char,
) -> c_int {
    not_provided(
        c,
        Call::GetStringStatus,
        "there is no pending step to describe (fmi2DoStep is synchronous)",
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn resource_uris() {
        assert_eq!(
            resource_path("file:///tmp/a%20b/resources"),
            Some(PathBuf::from("/tmp/a b/resources"))
        );
        assert_eq!(resource_path("file:/tmp/x"), Some(PathBuf::from("/tmp/x")));
        assert_eq!(
            resource_path("file://localhost/tmp/x"),
            Some(PathBuf::from("/tmp/x"))
        );
        assert_eq!(resource_path("http://x"), None);
    }

    #[test]
    fn windows_resource_uris_keep_the_drive_letter_and_unc_host() {
        let windows = |uri| resource_path_on(uri, true);
        assert_eq!(
            windows("file:///C:/Users/a%20b/Temp/fmu/resources/"),
            Some(PathBuf::from("C:/Users/a b/Temp/fmu/resources/"))
        );
        assert_eq!(
            windows("file://localhost/Z:/tmp/x"),
            Some(PathBuf::from("Z:/tmp/x"))
        );
        assert_eq!(
            windows("file://server/share/x"),
            Some(PathBuf::from("//server/share/x"))
        );
        // the same URI on Unix is a path from the root
        assert_eq!(
            resource_path_on("file:///C:/x", false),
            Some(PathBuf::from("/C:/x"))
        );
    }
}
