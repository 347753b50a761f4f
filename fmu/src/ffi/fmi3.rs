//! The FMI 3.0 Co-Simulation C API (`fmi3Functions.h`), exported unmangled: every function of
//! the header, so that importers which resolve all of them (fmpy does) load the binary. The
//! ones that act like their FMI 2.0 counterparts go through the same instance, table and
//! wrapper ([`super`]); the rest (Model Exchange, Scheduled Execution, Event Mode, clocks,
//! Configuration Mode, adjoint and directional derivatives, variable types the model has none
//! of) answer `fmi3Error` with the reason, never crash.
//!
//! What differs from FMI 2.0, and where it is handled:
//! * `fmi3InstantiateCoSimulation` takes a native resource path (not a URI) and the
//!   `instantiationToken` of the FMI 3.0 `modelDescription.xml`; it refuses `eventModeUsed`
//!   (`hasEventMode="false"`) and required intermediate variables
//!   (`providesIntermediateUpdate="false"`);
//! * `fmi3EnterInitializationMode` carries the experiment (start and stop time) that FMI 2.0
//!   set with `fmi2SetupExperiment`;
//! * after `fmi3ExitInitializationMode` the instance is in Step Mode (no Event Mode);
//! * `fmi3DoStep` reports `eventHandlingNeeded`, `terminateSimulation`, `earlyReturn` (all
//!   false) and `lastSuccessfulTime` through out-pointers;
//! * `fmi3Boolean` is a C `bool`, the logger is not variadic, the value reference of the
//!   independent variable `time` ([`crate::variables::vr::TIME`]) reads the communication time;
//! * FMI 3.0 has no input derivatives: a speed ramp is a sequence of speed values.
//!
//! # Safety contract of the entry points
//!
//! Every entry point is `unsafe extern "C"`. The master passes an instance returned by
//! fmi3InstantiateCoSimulation (anything else is refused by the registry) and arrays valid for
//! the lengths it gives, as the standard requires; NULL arrays with a nonzero length and NULL
//! out-pointers are refused with fmi3Error.

#![allow(non_snake_case)]

use std::ffi::{c_char, c_int, c_void};
use std::panic::{AssertUnwindSafe, catch_unwind};
use std::path::PathBuf;

use super::{
    Component, LogSink, Logger, Logger3, c_text, deserialize, done, free_instance, free_state,
    get_arrays, get_state, get_strings, none_of, quiet_panics, register_instance, serialize,
    serialized_size, set_arrays, set_debug_logging, set_state, set_strings, slice, text,
    with_instance, write_out,
};
use crate::calling_sequence::{Abi, Call};
use crate::instance::Instance;
use crate::model_description;
use crate::status::{Failure, Status};

/// An FMI 3.0 entry point `name` on the live instance `c`, checked as `call`.
fn with3(
    c: *mut c_void,
    call: Call,
    name: &'static str,
    f: impl FnOnce(&mut Component) -> Result<Status, Failure>,
) -> c_int {
    with_instance(c, Abi::Fmi3, call, name, f)
}

/// A function this FMU does not provide: `fmi3Error` with `why` (on a live instance; any other
/// handle is refused as usual).
fn not_provided(c: *mut c_void, name: &'static str, why: &'static str) -> c_int {
    with3(c, Call::NotProvided, name, |_| {
        Err(Failure::error(format!("{name}: {why}")))
    })
}

/// The values array of a scalar getter or setter must have one value per reference (the model
/// has no array variables).
fn scalar_counts(nvr: usize, n_values: usize) -> Result<(), Failure> {
    if nvr == n_values {
        Ok(())
    } else {
        Err(Failure::error(format!(
            "nValues = {n_values} but nValueReferences = {nvr}: every variable of RotorCrack is a \
             scalar"
        )))
    }
}

/// `fmi3GetVersion`.
#[unsafe(no_mangle)]
pub extern "C" fn fmi3GetVersion() -> *const c_char {
    c"3.0".as_ptr()
}

/// `fmi3InstantiateCoSimulation`: a new instance, or NULL with the reason logged.
///
/// # Safety
/// The strings are NULL or NUL-terminated; `log_message` is NULL or a callback that outlives
/// the instance; `required_intermediate` holds `n_required` references.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3InstantiateCoSimulation(
    instance_name: *const c_char,
    instantiation_token: *const c_char,
    resource_path: *const c_char,
    _visible: bool,
    logging_on: bool,
    event_mode_used: bool,
    _early_return_allowed: bool,
    _required_intermediate: *const u32,
    n_required: usize,
    environment: *mut c_void,
    log_message: Option<Logger3>,
    _intermediate_update: *const c_void,
) -> *mut c_void {
    quiet_panics();
    let made = catch_unwind(AssertUnwindSafe(|| {
        // SAFETY: NULL or NUL-terminated (the master's obligation)
        let name = unsafe { text(instance_name, "instanceName") }
            .unwrap_or("")
            .to_string();
        let sink = LogSink::new(
            log_message.map(Logger::Fmi3),
            environment,
            logging_on,
            &name,
        );
        let refuse = |sink: &LogSink, why: String| {
            sink.write(
                Status::Error,
                "logStatusError",
                &format!("fmi3InstantiateCoSimulation: {why}"),
            );
            std::ptr::null_mut()
        };
        if instance_name.is_null() {
            return refuse(&sink, "instanceName is NULL".into());
        }
        let expected = model_description::instantiation_token();
        // SAFETY: as for the name
        match unsafe { text(instantiation_token, "instantiationToken") } {
            Ok(t) if t == expected => {}
            Ok(t) => {
                return refuse(
                    &sink,
                    format!(
                        "instantiationToken {t} does not match this binary ({expected}): the \
                         modelDescription.xml belongs to another build"
                    ),
                );
            }
            Err(e) => return refuse(&sink, e.message),
        }
        if event_mode_used {
            return refuse(
                &sink,
                "eventModeUsed = true, but RotorCrack has no Event Mode (hasEventMode=\"false\")"
                    .into(),
            );
        }
        if n_required > 0 {
            return refuse(
                &sink,
                format!(
                    "{n_required} required intermediate variables, but RotorCrack provides no \
                     intermediate update (providesIntermediateUpdate=\"false\")"
                ),
            );
        }
        let resources = if resource_path.is_null() {
            None
        } else {
            // SAFETY: as for the name
            match unsafe { text(resource_path, "resourcePath") } {
                Ok(p) => Some(PathBuf::from(p)),
                Err(e) => return refuse(&sink, e.message),
            }
        };
        let comp = Component::new(Instance::new(&name, resources, Abi::Fmi3), Abi::Fmi3, sink);
        comp.log(
            Status::Ok,
            "logEvents",
            &format!("instantiated {name} (instantiationToken {expected})"),
        );
        register_instance(comp)
    }));
    made.unwrap_or(std::ptr::null_mut())
}

/// Log through a callback given to an instantiate function that does not make an instance.
fn refuse_kind(environment: *mut c_void, log_message: Option<Logger3>, why: &str) {
    if let Some(logger) = log_message {
        let (cat, msg) = (c_text("logStatusError"), c_text(why));
        // SAFETY: the master's callback, given two NUL-terminated strings
        unsafe {
            logger(
                environment,
                Status::Error as c_int,
                cat.as_ptr(),
                msg.as_ptr(),
            )
        };
    }
}

/// `fmi3InstantiateModelExchange`: NULL (RotorCrack is a co-simulation FMU).
///
/// # Safety
/// `log_message` is NULL or a valid callback.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3InstantiateModelExchange(
    _instance_name: *const c_char,
    _instantiation_token: *const c_char,
    _resource_path: *const c_char,
    _visible: bool,
    _logging_on: bool,
    environment: *mut c_void,
    log_message: Option<Logger3>,
) -> *mut c_void {
    refuse_kind(
        environment,
        log_message,
        "fmi3InstantiateModelExchange: RotorCrack is a co-simulation FMU only",
    );
    std::ptr::null_mut()
}

/// `fmi3InstantiateScheduledExecution`: NULL (RotorCrack is a co-simulation FMU).
///
/// # Safety
/// `log_message` is NULL or a valid callback.
#[unsafe(no_mangle)]
#[allow(clippy::too_many_arguments)]
pub unsafe extern "C" fn fmi3InstantiateScheduledExecution(
    _instance_name: *const c_char,
    _instantiation_token: *const c_char,
    _resource_path: *const c_char,
    _visible: bool,
    _logging_on: bool,
    environment: *mut c_void,
    log_message: Option<Logger3>,
    _clock_update: *const c_void,
    _lock_preemption: *const c_void,
    _unlock_preemption: *const c_void,
) -> *mut c_void {
    refuse_kind(
        environment,
        log_message,
        "fmi3InstantiateScheduledExecution: RotorCrack is a co-simulation FMU only",
    );
    std::ptr::null_mut()
}

/// `fmi3FreeInstance`: in any state; NULL, foreign and freed handles are ignored.
///
/// # Safety
/// `c` is NULL or a value returned by fmi3InstantiateCoSimulation.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3FreeInstance(c: *mut c_void) {
    free_instance(c, Abi::Fmi3);
}

/// `fmi3SetDebugLogging`.
///
/// # Safety
/// The handle is one `fmi3InstantiateCoSimulation` returned and arrays are valid for the lengths given: the
/// [safety contract](self#safety-contract-of-the-entry-points) of every entry point.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3SetDebugLogging(
    c: *mut c_void,
    logging_on: bool,
    n: usize,
    categories: *const *const c_char,
) -> c_int {
    with3(c, Call::SetDebugLogging, "fmi3SetDebugLogging", |comp| {
        // SAFETY: forwarded from the master
        unsafe { set_debug_logging(comp, logging_on, n, categories) }
    })
}

/// `fmi3EnterInitializationMode`: the experiment's start and stop time, then Initialization
/// Mode (FMI 2.0's `fmi2SetupExperiment` and `fmi2EnterInitializationMode` in one).
///
/// # Safety
/// The handle is one `fmi3InstantiateCoSimulation` returned and arrays are valid for the lengths given: the
/// [safety contract](self#safety-contract-of-the-entry-points) of every entry point.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3EnterInitializationMode(
    c: *mut c_void,
    _tolerance_defined: bool,
    _tolerance: f64,
    start_time: f64,
    stop_time_defined: bool,
    stop_time: f64,
) -> c_int {
    with3(
        c,
        Call::EnterInitializationMode,
        "fmi3EnterInitializationMode",
        |comp| {
            comp.instance
                .setup_experiment(start_time, stop_time_defined.then_some(stop_time))?;
            done(comp.instance.enter_initialization())
        },
    )
}

/// `fmi3ExitInitializationMode`: builds the model; the instance is then in Step Mode.
///
/// # Safety
/// The handle is one `fmi3InstantiateCoSimulation` returned and arrays are valid for the lengths given: the
/// [safety contract](self#safety-contract-of-the-entry-points) of every entry point.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3ExitInitializationMode(c: *mut c_void) -> c_int {
    with3(
        c,
        Call::ExitInitializationMode,
        "fmi3ExitInitializationMode",
        |comp| done(comp.instance.exit_initialization()),
    )
}

/// `fmi3Terminate`.
///
/// # Safety
/// The handle is one `fmi3InstantiateCoSimulation` returned and arrays are valid for the lengths given: the
/// [safety contract](self#safety-contract-of-the-entry-points) of every entry point.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3Terminate(c: *mut c_void) -> c_int {
    with3(c, Call::Terminate, "fmi3Terminate", |comp| {
        done(comp.instance.terminate())
    })
}

/// `fmi3Reset`.
///
/// # Safety
/// The handle is one `fmi3InstantiateCoSimulation` returned and arrays are valid for the lengths given: the
/// [safety contract](self#safety-contract-of-the-entry-points) of every entry point.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3Reset(c: *mut c_void) -> c_int {
    with3(c, Call::Reset, "fmi3Reset", |comp| {
        comp.instance.reset();
        comp.log(Status::Ok, "logEvents", "reset to the start values");
        Ok(Status::Ok)
    })
}

/// `fmi3GetFloat64` (the value reference [`crate::variables::vr::TIME`] reads the time).
///
/// # Safety
/// The handle is one `fmi3InstantiateCoSimulation` returned and arrays are valid for the lengths given: the
/// [safety contract](self#safety-contract-of-the-entry-points) of every entry point.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3GetFloat64(
    c: *mut c_void,
    vr: *const u32,
    nvr: usize,
    values: *mut f64,
    n_values: usize,
) -> c_int {
    with3(c, Call::GetReal, "fmi3GetFloat64", |comp| {
        scalar_counts(nvr, n_values)?;
        // SAFETY: arrays of `nvr` elements (the master's obligation)
        let (vrs, out) = unsafe { get_arrays(vr, nvr, values) }?;
        done(comp.instance.get_reals(vrs, out))
    })
}

/// `fmi3SetFloat64`.
///
/// # Safety
/// The handle is one `fmi3InstantiateCoSimulation` returned and arrays are valid for the lengths given: the
/// [safety contract](self#safety-contract-of-the-entry-points) of every entry point.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3SetFloat64(
    c: *mut c_void,
    vr: *const u32,
    nvr: usize,
    values: *const f64,
    n_values: usize,
) -> c_int {
    with3(c, Call::SetReal, "fmi3SetFloat64", |comp| {
        scalar_counts(nvr, n_values)?;
        // SAFETY: arrays of `nvr` elements (the master's obligation)
        let (vrs, vals) = unsafe { set_arrays(vr, nvr, values) }?;
        for (v, x) in vrs.iter().zip(vals) {
            comp.instance.set_real(*v, *x)?;
        }
        Ok(Status::Ok)
    })
}

/// `fmi3GetBoolean`.
///
/// # Safety
/// The handle is one `fmi3InstantiateCoSimulation` returned and arrays are valid for the lengths given: the
/// [safety contract](self#safety-contract-of-the-entry-points) of every entry point.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3GetBoolean(
    c: *mut c_void,
    vr: *const u32,
    nvr: usize,
    values: *mut bool,
    n_values: usize,
) -> c_int {
    with3(c, Call::GetBoolean, "fmi3GetBoolean", |comp| {
        scalar_counts(nvr, n_values)?;
        // SAFETY: arrays of `nvr` elements (the master's obligation)
        let (vrs, out) = unsafe { get_arrays(vr, nvr, values) }?;
        for (v, o) in vrs.iter().zip(out.iter_mut()) {
            *o = comp.instance.get_boolean(*v)?;
        }
        Ok(Status::Ok)
    })
}

/// `fmi3SetBoolean`.
///
/// # Safety
/// The handle is one `fmi3InstantiateCoSimulation` returned and arrays are valid for the lengths given: the
/// [safety contract](self#safety-contract-of-the-entry-points) of every entry point.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3SetBoolean(
    c: *mut c_void,
    vr: *const u32,
    nvr: usize,
    values: *const bool,
    n_values: usize,
) -> c_int {
    with3(c, Call::SetBoolean, "fmi3SetBoolean", |comp| {
        scalar_counts(nvr, n_values)?;
        // read as bytes: a master's `bool` array may hold values other than 0 and 1, which
        // are not valid Rust `bool`s; any nonzero byte is true, as in C
        // SAFETY: arrays of `nvr` one-byte elements (the master's obligation)
        let (vrs, vals) = unsafe { set_arrays(vr, nvr, values as *const u8) }?;
        for (v, x) in vrs.iter().zip(vals) {
            comp.instance.set_boolean(*v, *x != 0)?;
        }
        Ok(Status::Ok)
    })
}

/// `fmi3GetString`: the strings stay valid until the next call on the instance.
///
/// # Safety
/// The handle is one `fmi3InstantiateCoSimulation` returned and arrays are valid for the lengths given: the
/// [safety contract](self#safety-contract-of-the-entry-points) of every entry point.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3GetString(
    c: *mut c_void,
    vr: *const u32,
    nvr: usize,
    values: *mut *const c_char,
    n_values: usize,
) -> c_int {
    with3(c, Call::GetString, "fmi3GetString", |comp| {
        scalar_counts(nvr, n_values)?;
        // SAFETY: arrays of `nvr` elements (the master's obligation)
        let (vrs, out) = unsafe { get_arrays(vr, nvr, values) }?;
        get_strings(comp, vrs, out)
    })
}

/// `fmi3SetString`.
///
/// # Safety
/// The handle is one `fmi3InstantiateCoSimulation` returned and arrays are valid for the lengths given: the
/// [safety contract](self#safety-contract-of-the-entry-points) of every entry point.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3SetString(
    c: *mut c_void,
    vr: *const u32,
    nvr: usize,
    values: *const *const c_char,
    n_values: usize,
) -> c_int {
    with3(c, Call::SetString, "fmi3SetString", |comp| {
        scalar_counts(nvr, n_values)?;
        // SAFETY: arrays of `nvr` elements; each value a NUL-terminated string (the master's
        // obligation)
        unsafe {
            let (vrs, vals) = set_arrays(vr, nvr, values)?;
            set_strings(comp, vrs, vals)
        }
    })
}

/// Getters and setters of the variable types the model has none of: an empty request
/// succeeds, any value reference is an error.
macro_rules! no_variables_of_type {
    ($get:ident, $set:ident, $t:ty, $type_name:literal) => {
        #[doc = concat!("`", stringify!($get), "`: RotorCrack has no ", $type_name, " variables.")]
        ///
        /// # Safety
        /// The handle is one `fmi3InstantiateCoSimulation` returned and arrays are valid for the lengths given: the
        /// [safety contract](self#safety-contract-of-the-entry-points) of every entry point.
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn $get(
            c: *mut c_void,
            vr: *const u32,
            nvr: usize,
            _values: *mut $t,
            _n_values: usize,
        ) -> c_int {
            with3(c, Call::GetInteger, stringify!($get), |_| {
                // SAFETY: `nvr` references (the master's obligation)
                none_of($type_name, unsafe { slice(vr, nvr, "valueReferences") }?)
            })
        }

        #[doc = concat!("`", stringify!($set), "`: RotorCrack has no ", $type_name, " variables.")]
        ///
        /// # Safety
        /// The handle is one `fmi3InstantiateCoSimulation` returned and arrays are valid for the lengths given: the
        /// [safety contract](self#safety-contract-of-the-entry-points) of every entry point.
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn $set(
            c: *mut c_void,
            vr: *const u32,
            nvr: usize,
            _values: *const $t,
            _n_values: usize,
        ) -> c_int {
            with3(c, Call::SetInteger, stringify!($set), |_| {
                // SAFETY: `nvr` references (the master's obligation)
                none_of($type_name, unsafe { slice(vr, nvr, "valueReferences") }?)
            })
        }
    };
}

no_variables_of_type!(fmi3GetFloat32, fmi3SetFloat32, f32, "Float32");
no_variables_of_type!(fmi3GetInt8, fmi3SetInt8, i8, "Int8");
no_variables_of_type!(fmi3GetUInt8, fmi3SetUInt8, u8, "UInt8");
no_variables_of_type!(fmi3GetInt16, fmi3SetInt16, i16, "Int16");
no_variables_of_type!(fmi3GetUInt16, fmi3SetUInt16, u16, "UInt16");
no_variables_of_type!(fmi3GetInt32, fmi3SetInt32, i32, "Int32");
no_variables_of_type!(fmi3GetUInt32, fmi3SetUInt32, u32, "UInt32");
no_variables_of_type!(fmi3GetInt64, fmi3SetInt64, i64, "Int64");
no_variables_of_type!(fmi3GetUInt64, fmi3SetUInt64, u64, "UInt64");

/// `fmi3GetBinary`: RotorCrack has no Binary variables.
///
/// # Safety
/// The handle is one `fmi3InstantiateCoSimulation` returned and arrays are valid for the lengths given: the
/// [safety contract](self#safety-contract-of-the-entry-points) of every entry point.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3GetBinary(
    c: *mut c_void,
    vr: *const u32,
    nvr: usize,
    _value_sizes: *mut usize,
    _values: *mut *const u8,
    _n_values: usize,
) -> c_int {
    with3(c, Call::GetInteger, "fmi3GetBinary", |_| {
        // SAFETY: `nvr` references (the master's obligation)
        none_of("Binary", unsafe { slice(vr, nvr, "valueReferences") }?)
    })
}

/// `fmi3SetBinary`: RotorCrack has no Binary variables.
///
/// # Safety
/// The handle is one `fmi3InstantiateCoSimulation` returned and arrays are valid for the lengths given: the
/// [safety contract](self#safety-contract-of-the-entry-points) of every entry point.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3SetBinary(
    c: *mut c_void,
    vr: *const u32,
    nvr: usize,
    _value_sizes: *const usize,
    _values: *const *const u8,
    _n_values: usize,
) -> c_int {
    with3(c, Call::SetInteger, "fmi3SetBinary", |_| {
        // SAFETY: `nvr` references (the master's obligation)
        none_of("Binary", unsafe { slice(vr, nvr, "valueReferences") }?)
    })
}

/// `fmi3GetFMUState`: a new state when `*state` is NULL, else the given one overwritten.
///
/// # Safety
/// The [safety contract](self#safety-contract-of-the-entry-points) of every entry point; `state` is valid for a read and a write.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3GetFMUState(c: *mut c_void, state: *mut *mut c_void) -> c_int {
    with3(c, Call::GetFmuState, "fmi3GetFMUState", |comp| {
        // SAFETY: forwarded from the master
        unsafe { get_state(comp, state) }
    })
}

/// `fmi3SetFMUState`: restores the state, parameters included.
///
/// # Safety
/// The handle is one `fmi3InstantiateCoSimulation` returned and arrays are valid for the lengths given: the
/// [safety contract](self#safety-contract-of-the-entry-points) of every entry point.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3SetFMUState(c: *mut c_void, state: *mut c_void) -> c_int {
    with3(c, Call::SetFmuState, "fmi3SetFMUState", |comp| {
        set_state(comp, state)
    })
}

/// `fmi3FreeFMUState`: a NULL `*state` is a no-op.
///
/// # Safety
/// The [safety contract](self#safety-contract-of-the-entry-points) of every entry point; `state` is valid for a read and a write.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3FreeFMUState(c: *mut c_void, state: *mut *mut c_void) -> c_int {
    with3(c, Call::FreeFmuState, "fmi3FreeFMUState", |comp| {
        // SAFETY: forwarded from the master
        unsafe { free_state(comp, state) }
    })
}

/// `fmi3SerializedFMUStateSize`.
///
/// # Safety
/// The handle is one `fmi3InstantiateCoSimulation` returned and arrays are valid for the lengths given: the
/// [safety contract](self#safety-contract-of-the-entry-points) of every entry point.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3SerializedFMUStateSize(
    c: *mut c_void,
    state: *mut c_void,
    size: *mut usize,
) -> c_int {
    with3(
        c,
        Call::SerializedFmuStateSize,
        "fmi3SerializedFMUStateSize",
        // SAFETY: forwarded from the master
        |comp| unsafe { serialized_size(comp, state, size) },
    )
}

/// `fmi3SerializeFMUState`: the bytes, padded with spaces to `size`.
///
/// # Safety
/// The [safety contract](self#safety-contract-of-the-entry-points) of every entry point; `bytes` is valid for `size` bytes.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3SerializeFMUState(
    c: *mut c_void,
    state: *mut c_void,
    bytes: *mut u8,
    size: usize,
) -> c_int {
    with3(
        c,
        Call::SerializeFmuState,
        "fmi3SerializeFMUState",
        // SAFETY: forwarded from the master
        |comp| unsafe { serialize(comp, state, bytes, size) },
    )
}

/// `fmi3DeserializeFMUState`: into `*state` when it is a state of this instance, else a new one.
///
/// # Safety
/// The [safety contract](self#safety-contract-of-the-entry-points) of every entry point; `bytes` holds `size` bytes, `state` is valid for a read
/// and a write.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3DeserializeFMUState(
    c: *mut c_void,
    bytes: *const u8,
    size: usize,
    state: *mut *mut c_void,
) -> c_int {
    with3(
        c,
        Call::DeSerializeFmuState,
        "fmi3DeserializeFMUState",
        // SAFETY: forwarded from the master
        |comp| unsafe { deserialize(comp, bytes, size, state) },
    )
}

/// `fmi3DoStep`: synchronous; `fmi3Discard` (state of the step's start kept,
/// `lastSuccessfulTime` its start) when the step cannot be completed.
///
/// # Safety
/// The [safety contract](self#safety-contract-of-the-entry-points) of every entry point; the four out-pointers are valid for a write.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3DoStep(
    c: *mut c_void,
    current_communication_point: f64,
    communication_step_size: f64,
    _no_set_fmu_state_prior: bool,
    event_handling_needed: *mut bool,
    terminate_simulation: *mut bool,
    early_return: *mut bool,
    last_successful_time: *mut f64,
) -> c_int {
    with3(c, Call::DoStep, "fmi3DoStep", |comp| {
        for (p, what) in [
            (event_handling_needed, "eventHandlingNeeded"),
            (terminate_simulation, "terminateSimulation"),
            (early_return, "earlyReturn"),
        ] {
            // SAFETY: valid for a write when not NULL (the master's obligation)
            unsafe { write_out(p, false, what) }?;
        }
        if last_successful_time.is_null() {
            return Err(Failure::error("lastSuccessfulTime is NULL"));
        }
        let stepped = comp
            .instance
            .do_step(current_communication_point, communication_step_size);
        // SAFETY: non-null, valid by contract
        unsafe { last_successful_time.write(comp.instance.time_s()) };
        done(stepped)
    })
}

/// FMI 3.0 functions this FMU does not provide, each answering `fmi3Error` with its reason.
macro_rules! not_provided {
    ($why:expr, $( $name:ident ( $( $arg:ident : $t:ty ),* ) ; )+) => {
        $(
            #[doc = concat!("`", stringify!($name), "`: not provided (`fmi3Error`).")]
            ///
            /// # Safety
            /// The handle is one `fmi3InstantiateCoSimulation` returned and arrays are valid for the lengths given: the
/// [safety contract](self#safety-contract-of-the-entry-points) of every entry point.
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn $name(c: *mut c_void, $( $arg: $t ),*) -> c_int {
                $( let _ = $arg; )*
                not_provided(c, stringify!($name), $why)
            }
        )+
    };
}

not_provided!(
    "RotorCrack has no Event Mode (hasEventMode=\"false\"): after fmi3ExitInitializationMode \
     the instance is in Step Mode",
    fmi3EnterEventMode();
    fmi3EnterStepMode();
    fmi3EvaluateDiscreteStates();
    fmi3UpdateDiscreteStates(a: *mut bool, b: *mut bool, d: *mut bool, e: *mut bool, f: *mut bool,
        g: *mut f64);
);

not_provided!(
    "RotorCrack has no clocks",
    fmi3GetClock(vr: *const u32, n: usize, v: *mut bool);
    fmi3SetClock(vr: *const u32, n: usize, v: *const bool);
    fmi3GetIntervalDecimal(vr: *const u32, n: usize, v: *mut f64, q: *mut c_int);
    fmi3GetIntervalFraction(vr: *const u32, n: usize, v: *mut u64, r: *mut u64, q: *mut c_int);
    fmi3GetShiftDecimal(vr: *const u32, n: usize, v: *mut f64);
    fmi3GetShiftFraction(vr: *const u32, n: usize, v: *mut u64, r: *mut u64);
    fmi3SetIntervalDecimal(vr: *const u32, n: usize, v: *const f64);
    fmi3SetIntervalFraction(vr: *const u32, n: usize, v: *const u64, r: *const u64);
    fmi3SetShiftDecimal(vr: *const u32, n: usize, v: *const f64);
    fmi3SetShiftFraction(vr: *const u32, n: usize, v: *const u64, r: *const u64);
    fmi3ActivateModelPartition(vr: u32, t: f64);
);

not_provided!(
    "RotorCrack has no structural parameters (no Configuration Mode)",
    fmi3EnterConfigurationMode();
    fmi3ExitConfigurationMode();
);

not_provided!(
    "RotorCrack provides no partial derivatives (providesDirectionalDerivatives=\"false\", \
     providesAdjointDerivatives=\"false\")",
    fmi3GetDirectionalDerivative(u: *const u32, nu: usize, k: *const u32, nk: usize,
        s: *const f64, ns: usize, out: *mut f64, nout: usize);
    fmi3GetAdjointDerivative(u: *const u32, nu: usize, k: *const u32, nk: usize,
        s: *const f64, ns: usize, out: *mut f64, nout: usize);
);

not_provided!(
    "RotorCrack provides no output derivatives (maxOutputDerivativeOrder=\"0\")",
    fmi3GetOutputDerivatives(vr: *const u32, n: usize, o: *const i32, v: *mut f64, nv: usize);
);

not_provided!(
    "the dependencies are declared in modelDescription.xml (no output depends directly on an \
     input; providesPerElementDependencies=\"false\")",
    fmi3GetNumberOfVariableDependencies(vr: u32, n: *mut usize);
    fmi3GetVariableDependencies(vr: u32, e: *mut usize, i: *mut u32, ei: *mut usize,
        k: *mut c_int, n: usize);
);

not_provided!(
    "RotorCrack is a co-simulation FMU (no Model Exchange)",
    fmi3EnterContinuousTimeMode();
    fmi3CompletedIntegratorStep(a: bool, b: *mut bool, d: *mut bool);
    fmi3SetTime(t: f64);
    fmi3SetContinuousStates(x: *const f64, n: usize);
    fmi3GetContinuousStateDerivatives(x: *mut f64, n: usize);
    fmi3GetEventIndicators(x: *mut f64, n: usize);
    fmi3GetContinuousStates(x: *mut f64, n: usize);
    fmi3GetNominalsOfContinuousStates(x: *mut f64, n: usize);
    fmi3GetNumberOfEventIndicators(n: *mut usize);
    fmi3GetNumberOfContinuousStates(n: *mut usize);
);
