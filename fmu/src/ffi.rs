//! The FMI 2.0 Co-Simulation C API (`fmi2Functions.h`), exported unmangled.
//!
//! Every entry point that acts on an instance
//! * is checked against the FMI 2.0 calling-sequence table ([`crate::calls`]) before it runs,
//!   in one wrapper (`with_component`), which also maps every outcome to its status;
//! * checks its pointers (NULL arrays with a nonzero length, unknown component or state
//!   handles) and returns `fmi2Error` with a message instead of dereferencing them;
//! * looks the component up in the registry of live instances, so a freed, foreign or garbage
//!   handle is refused (and `fmi2FreeInstance` twice is harmless); the registry holds
//!   addresses only, no model data: instances share nothing;
//! * runs inside `catch_unwind`, so a panic (a bug) becomes `fmi2Fatal` with a message and
//!   never unwinds into the master;
//! * reports failures through the master's logger, always with `"%s"` as the format string.
//!
//! # Safety
//! The master must pass pointers that are valid for the lengths it gives (as the standard
//! requires); what can be checked without that (NULL, handles) is checked.

#![allow(non_snake_case)]

use std::collections::HashSet;
use std::ffi::{CStr, CString, c_char, c_int, c_void};
use std::panic::{AssertUnwindSafe, catch_unwind};
use std::path::PathBuf;
use std::sync::{Mutex, Once};

use crate::calls::Call;
use crate::instance::{Failure, Instance, Mode, Snapshot, Status};
use crate::variables::{self, LOG_CATEGORIES};

type Logger =
    unsafe extern "C" fn(*mut c_void, *const c_char, c_int, *const c_char, *const c_char, ...);

/// `fmi2CallbackFunctions` (all fields are part of the C layout; the memory and step-finished
/// callbacks are not used: `canNotUseMemoryManagementFunctions="true"`, synchronous steps).
#[repr(C)]
#[allow(dead_code)]
pub struct CallbackFunctions {
    logger: Option<Logger>,
    allocate_memory: Option<unsafe extern "C" fn(usize, usize) -> *mut c_void>,
    free_memory: Option<unsafe extern "C" fn(*mut c_void)>,
    step_finished: Option<unsafe extern "C" fn(*mut c_void, c_int)>,
    component_environment: *mut c_void,
}

const ERROR: c_int = Status::Error as c_int;
const CO_SIMULATION: c_int = 1;
const LAST_SUCCESSFUL_TIME: c_int = 2;
const TERMINATED: c_int = 3;

struct Component {
    instance: Instance,
    logger: Option<Logger>,
    env: *mut c_void,
    logging_on: bool,
    categories: Vec<bool>,
    name: CString,
    /// strings handed out by fmi2GetString (valid until the next call)
    strings: Vec<CString>,
    /// FMU states created by this instance
    states: HashSet<usize>,
}

/// Addresses of live components.
static LIVE: Mutex<Option<HashSet<usize>>> = Mutex::new(None);

fn live() -> std::sync::MutexGuard<'static, Option<HashSet<usize>>> {
    LIVE.lock().unwrap_or_else(|e| e.into_inner())
}

fn quiet_panics() {
    static HOOK: Once = Once::new();
    HOOK.call_once(|| {
        // panics are caught and reported through the logger; do not also print them
        std::panic::set_hook(Box::new(|_| {}));
    });
}

fn c_text(s: &str) -> CString {
    CString::new(s.replace('\0', " ")).expect("NUL removed")
}

impl Component {
    fn log(&self, status: Status, category: &str, message: &str) {
        let Some(logger) = self.logger else { return };
        let index = LOG_CATEGORIES.iter().position(|(n, _)| *n == category);
        let enabled = status >= Status::Error
            || (self.logging_on && index.is_none_or(|i| self.categories[i]));
        if !enabled {
            return;
        }
        let (cat, msg) = (c_text(category), c_text(message));
        // SAFETY: the logger is the master's callback; "%s" consumes exactly one string
        unsafe {
            logger(
                self.env,
                self.name.as_ptr(),
                status as c_int,
                cat.as_ptr(),
                c"%s".as_ptr(),
                msg.as_ptr(),
            );
        }
    }

    fn flush(&mut self) {
        for (status, category, message) in std::mem::take(&mut self.instance.log) {
            self.log(status, category, &message);
        }
    }
}

fn panic_text(p: &(dyn std::any::Any + Send)) -> String {
    p.downcast_ref::<String>()
        .cloned()
        .or_else(|| p.downcast_ref::<&str>().map(|s| s.to_string()))
        .unwrap_or_else(|| "unknown panic".into())
}

/// Run `f` on the live component `c` as the FMI entry point `call`: the handle is looked up in
/// the registry, the call checked against the calling-sequence table ([`crate::calls`]) before
/// `f` runs, a panic inside caught, and the outcome mapped to the FMI status in one place:
///
/// * `Ok(status)`: that status (OK or Warning);
/// * `Err(failure)` with `fmi2Error`: logged, and the instance enters the error state (the
///   standard: "the simulation cannot be continued with this FMU instance");
/// * `Err(failure)` with `fmi2Discard`: logged; the instance chose its state (stepFailed);
/// * a caught panic (a bug): logged, `fmi2Fatal`, and the instance accepts nothing but free.
fn with_component(
    c: *mut c_void,
    call: Call,
    f: impl FnOnce(&mut Component) -> Result<Status, Failure>,
) -> c_int {
    if c.is_null() || !live().as_ref().is_some_and(|s| s.contains(&(c as usize))) {
        return ERROR;
    }
    // SAFETY: `c` is a live component created by fmi2Instantiate (checked above) and the
    // master calls one instance from one thread at a time (FMI 2.0 section 2.1.5)
    let comp = unsafe { &mut *(c as *mut Component) };
    quiet_panics();
    let result = catch_unwind(AssertUnwindSafe(|| {
        comp.instance.check(call)?;
        f(comp)
    }));
    // SAFETY: as above; the closure's borrow has ended
    let comp = unsafe { &mut *(c as *mut Component) };
    let status = match result {
        Ok(Ok(s)) => s,
        Ok(Err(e)) => {
            if e.status == Status::Error {
                comp.instance.fail(e.message.clone());
            }
            comp.flush();
            let category = match e.status {
                Status::Discard => "logStatusDiscard",
                Status::Fatal => "logStatusFatal",
                _ => "logStatusError",
            };
            comp.log(e.status, category, &e.message);
            e.status
        }
        Err(p) => {
            let msg = format!(
                "{}: internal error (a bug in RotorCrack, please report it): {}; the instance \
                 can only be freed",
                call.name(),
                panic_text(p.as_ref())
            );
            comp.instance.fatal();
            comp.log(Status::Fatal, "logStatusFatal", &msg);
            Status::Fatal
        }
    };
    comp.flush();
    status as c_int
}

fn done(r: Result<(), Failure>) -> Result<Status, Failure> {
    r.map(|_| Status::Ok)
}

/// A slice from a C array, refusing NULL with a nonzero length.
///
/// # Safety
/// `p` must point to `n` valid elements when it is not NULL (the master's obligation).
unsafe fn slice<'a, T>(p: *const T, n: usize, what: &str) -> Result<&'a [T], Failure> {
    if n == 0 {
        return Ok(&[]);
    }
    if p.is_null() {
        return Err(Failure::error(format!("{what} is NULL with length {n}")));
    }
    // SAFETY: non-null; the caller guarantees n valid elements
    Ok(unsafe { std::slice::from_raw_parts(p, n) })
}

/// A mutable slice from a C array, refusing NULL with a nonzero length.
///
/// # Safety
/// As [`slice`], and nothing else may access the elements while the slice lives.
unsafe fn slice_mut<'a, T>(p: *mut T, n: usize, what: &str) -> Result<&'a mut [T], Failure> {
    if n == 0 {
        return Ok(&mut []);
    }
    if p.is_null() {
        return Err(Failure::error(format!("{what} is NULL with length {n}")));
    }
    // SAFETY: non-null; the caller guarantees n valid, unaliased elements
    Ok(unsafe { std::slice::from_raw_parts_mut(p, n) })
}

/// The value references and values of a setter: `vr[nvr]`, `value[nvr]`.
///
/// # Safety
/// As [`slice`] for both arrays.
unsafe fn set_arrays<'a, T>(
    vr: *const u32,
    nvr: usize,
    value: *const T,
) -> Result<(&'a [u32], &'a [T]), Failure> {
    // SAFETY: forwarded from the caller
    unsafe { Ok((slice(vr, nvr, "vr")?, slice(value, nvr, "value")?)) }
}

/// The value references and the output array of a getter: `vr[nvr]`, `value[nvr]`.
///
/// # Safety
/// As [`slice`] and [`slice_mut`].
unsafe fn get_arrays<'a, T>(
    vr: *const u32,
    nvr: usize,
    value: *mut T,
) -> Result<(&'a [u32], &'a mut [T]), Failure> {
    // SAFETY: forwarded from the caller
    unsafe { Ok((slice(vr, nvr, "vr")?, slice_mut(value, nvr, "value")?)) }
}

/// A NUL-terminated UTF-8 string.
///
/// # Safety
/// `p` must be NULL or point to a NUL-terminated string that outlives the returned slice.
unsafe fn text<'a>(p: *const c_char, what: &str) -> Result<&'a str, Failure> {
    if p.is_null() {
        return Err(Failure::error(format!("{what} is NULL")));
    }
    // SAFETY: non-null, NUL-terminated by contract
    unsafe { CStr::from_ptr(p) }
        .to_str()
        .map_err(|_| Failure::error(format!("{what} is not valid UTF-8")))
}

/// Write through an out-pointer, refusing NULL.
///
/// # Safety
/// `p` must be NULL or valid for a write of one `T`.
unsafe fn write_out<T>(p: *mut T, value: T, what: &str) -> Result<(), Failure> {
    if p.is_null() {
        return Err(Failure::error(format!("{what} is NULL")));
    }
    // SAFETY: non-null; valid by contract
    unsafe { p.write(value) };
    Ok(())
}

/// `file:///dir/` or `file:/dir` (percent-encoded) to a path.
fn resource_path(uri: &str) -> Option<PathBuf> {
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
    Some(PathBuf::from(String::from_utf8(out).ok()?))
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
        let mut comp = Box::new(Component {
            instance: Instance::new(&name, None),
            logger: f.logger,
            env: f.component_environment,
            logging_on: logging_on != 0,
            categories: vec![true; LOG_CATEGORIES.len()],
            name: c_text(&name),
            strings: Vec::new(),
            states: HashSet::new(),
        });
        let refuse = |comp: &Component, why: String| {
            comp.log(Status::Error, "logStatusError", &why);
            std::ptr::null_mut()
        };
        if instance_name.is_null() {
            return refuse(&comp, "fmi2Instantiate: instanceName is NULL".into());
        }
        if fmu_type != CO_SIMULATION {
            return refuse(
                &comp,
                format!(
                    "fmi2Instantiate: RotorCrack is a co-simulation FMU only (fmuType {fmu_type})"
                ),
            );
        }
        let expected = variables::guid();
        // SAFETY: as for the name
        match unsafe { text(guid, "fmuGUID") } {
            Ok(g) if g == expected => {}
            Ok(g) => {
                return refuse(
                    &comp,
                    format!("fmi2Instantiate: GUID {g} does not match this binary ({expected})"),
                );
            }
            Err(e) => return refuse(&comp, format!("fmi2Instantiate: {}", e.message)),
        }
        let resources = if resource_location.is_null() {
            None
        } else {
            // SAFETY: as for the name
            match unsafe { text(resource_location, "fmuResourceLocation") } {
                Ok(uri) => resource_path(uri),
                Err(e) => return refuse(&comp, format!("fmi2Instantiate: {}", e.message)),
            }
        };
        comp.instance = Instance::new(&name, resources);
        comp.log(
            Status::Ok,
            "logEvents",
            &format!("instantiated {name} (GUID {expected})"),
        );
        let ptr = Box::into_raw(comp) as *mut c_void;
        live().get_or_insert_with(HashSet::new).insert(ptr as usize);
        ptr
    }));
    made.unwrap_or(std::ptr::null_mut())
}

/// `fmi2FreeInstance`: in any state; NULL, foreign and freed handles are ignored.
///
/// # Safety
/// `c` is NULL or a value returned by fmi2Instantiate.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2FreeInstance(c: *mut c_void) {
    if c.is_null() {
        return;
    }
    let removed = live().as_mut().is_some_and(|s| s.remove(&(c as usize)));
    if !removed {
        return; // not ours, or freed already: nothing to do
    }
    let _ = catch_unwind(AssertUnwindSafe(|| {
        // SAFETY: `c` was created by Box::into_raw in fmi2Instantiate and is removed from the
        // registry, so this is the only owner
        let comp = unsafe { Box::from_raw(c as *mut Component) };
        for s in &comp.states {
            // SAFETY: every registered state was made by Box::into_raw in `register_state`
            // and is owned by this instance alone
            drop(unsafe { Box::from_raw(*s as *mut Snapshot) });
        }
        drop(comp);
    }));
}

// Every entry point below is `unsafe extern "C"`.
//
// # Safety
// The master passes a component returned by fmi2Instantiate (anything else is refused by the
// registry) and arrays valid for the lengths it gives, as the standard requires; NULL arrays
// with a nonzero length and NULL out-pointers are refused with fmi2Error.

/// `fmi2SetDebugLogging`.
///
/// # Safety
/// See the note above the entry points.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SetDebugLogging(
    c: *mut c_void,
    logging_on: c_int,
    n: usize,
    categories: *const *const c_char,
) -> c_int {
    with_component(c, Call::SetDebugLogging, |comp| {
        // SAFETY: `categories` holds `n` pointers (the master's obligation)
        let names = unsafe { slice(categories, n, "categories") }?;
        let mut enabled = vec![n == 0; LOG_CATEGORIES.len()];
        for &p in names {
            // SAFETY: each category is a NUL-terminated string
            let name = unsafe { text(p, "category") }?;
            match LOG_CATEGORIES.iter().position(|(c, _)| *c == name) {
                Some(i) => enabled[i] = true,
                None => {
                    return Err(Failure::error(format!(
                        "unknown log category {name:?} (known: {})",
                        LOG_CATEGORIES
                            .iter()
                            .map(|c| c.0)
                            .collect::<Vec<_>>()
                            .join(", ")
                    )));
                }
            }
        }
        comp.logging_on = logging_on != 0;
        comp.categories = enabled;
        Ok(Status::Ok)
    })
}

/// `fmi2SetupExperiment`.
///
/// # Safety
/// See the note above the entry points.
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
/// See the note above the entry points.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2EnterInitializationMode(c: *mut c_void) -> c_int {
    with_component(c, Call::EnterInitializationMode, |comp| {
        done(comp.instance.enter_initialization())
    })
}

/// `fmi2ExitInitializationMode`.
///
/// # Safety
/// See the note above the entry points.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2ExitInitializationMode(c: *mut c_void) -> c_int {
    with_component(c, Call::ExitInitializationMode, |comp| {
        done(comp.instance.exit_initialization())
    })
}

/// `fmi2Terminate`.
///
/// # Safety
/// See the note above the entry points.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2Terminate(c: *mut c_void) -> c_int {
    with_component(c, Call::Terminate, |comp| done(comp.instance.terminate()))
}

/// `fmi2Reset`.
///
/// # Safety
/// See the note above the entry points.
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
/// See the note above the entry points.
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

/// The model has no Integer variables: an empty request succeeds, any reference is an error.
fn no_integers(vrs: &[u32]) -> Result<Status, Failure> {
    match vrs.first() {
        None => Ok(Status::Ok),
        Some(v) => Err(Failure::error(format!(
            "RotorCrack has no Integer variables (value reference {v})"
        ))),
    }
}

/// `fmi2GetInteger`.
///
/// # Safety
/// See the note above the entry points.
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
        no_integers(vrs)
    })
}

/// `fmi2GetBoolean`.
///
/// # Safety
/// See the note above the entry points.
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
/// See the note above the entry points.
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
        let mut strings = Vec::with_capacity(nvr);
        for v in vrs {
            strings.push(c_text(&comp.instance.get_string(*v)?));
        }
        for (o, s) in out.iter_mut().zip(&strings) {
            *o = s.as_ptr();
        }
        comp.strings = strings;
        Ok(Status::Ok)
    })
}

/// `fmi2SetReal`.
///
/// # Safety
/// See the note above the entry points.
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
/// See the note above the entry points.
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
        no_integers(vrs)
    })
}

/// `fmi2SetBoolean`.
///
/// # Safety
/// See the note above the entry points.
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
/// See the note above the entry points.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SetString(
    c: *mut c_void,
    vr: *const u32,
    nvr: usize,
    value: *const *const c_char,
) -> c_int {
    with_component(c, Call::SetString, |comp| {
        // SAFETY: arrays of `nvr` elements (the master's obligation)
        let (vrs, vals) = unsafe { set_arrays(vr, nvr, value) }?;
        for (v, p) in vrs.iter().zip(vals) {
            // SAFETY: each value is a NUL-terminated string
            let s = unsafe { text(*p, "string value") }?;
            comp.instance.set_string(*v, s)?;
        }
        Ok(Status::Ok)
    })
}

/// The snapshot behind an FMU state handle of this instance.
fn own_state(comp: &Component, s: *mut c_void) -> Result<&'static mut Snapshot, Failure> {
    if s.is_null() {
        return Err(Failure::error("FMU state is NULL"));
    }
    if !comp.states.contains(&(s as usize)) {
        return Err(Failure::error(
            "FMU state was not created by this instance, or was freed",
        ));
    }
    // SAFETY: created by Box::into_raw in `register_state` and still registered to this
    // instance, which is the only one that frees it
    Ok(unsafe { &mut *(s as *mut Snapshot) })
}

fn register_state(comp: &mut Component, snap: Snapshot) -> *mut c_void {
    let p = Box::into_raw(Box::new(snap)) as *mut c_void;
    comp.states.insert(p as usize);
    p
}

/// `fmi2GetFMUstate`: a new state when `*state` is NULL, else the given one overwritten.
///
/// # Safety
/// See the note above the entry points; `state` is valid for a read and a write.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetFMUstate(c: *mut c_void, state: *mut *mut c_void) -> c_int {
    with_component(c, Call::GetFmuState, |comp| {
        if state.is_null() {
            return Err(Failure::error("FMUstate is NULL"));
        }
        let snap = comp.instance.snapshot()?;
        // SAFETY: non-null out-pointer, valid by contract
        let current = unsafe { *state };
        if current.is_null() {
            let p = register_state(comp, snap);
            // SAFETY: as above
            unsafe { *state = p };
        } else {
            *own_state(comp, current)? = snap;
        }
        Ok(Status::Ok)
    })
}

/// `fmi2SetFMUstate`.
///
/// # Safety
/// See the note above the entry points.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SetFMUstate(c: *mut c_void, state: *mut c_void) -> c_int {
    with_component(c, Call::SetFmuState, |comp| {
        let s = own_state(comp, state)?.clone();
        done(comp.instance.restore(&s))
    })
}

/// `fmi2FreeFMUstate`: a NULL `*state` is a no-op.
///
/// # Safety
/// See the note above the entry points; `state` is valid for a read and a write.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2FreeFMUstate(c: *mut c_void, state: *mut *mut c_void) -> c_int {
    with_component(c, Call::FreeFmuState, |comp| {
        if state.is_null() {
            return Err(Failure::error("FMUstate is NULL"));
        }
        // SAFETY: non-null, valid by contract
        let current = unsafe { *state };
        if current.is_null() {
            return Ok(Status::Ok);
        }
        own_state(comp, current)?;
        comp.states.remove(&(current as usize));
        // SAFETY: created by Box::into_raw in `register_state`, just unregistered: the only owner
        drop(unsafe { Box::from_raw(current as *mut Snapshot) });
        // SAFETY: as above
        unsafe { *state = std::ptr::null_mut() };
        Ok(Status::Ok)
    })
}

/// `fmi2SerializedFMUstateSize`.
///
/// # Safety
/// See the note above the entry points.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SerializedFMUstateSize(
    c: *mut c_void,
    state: *mut c_void,
    size: *mut usize,
) -> c_int {
    with_component(c, Call::SerializedFmuStateSize, |comp| {
        let n = own_state(comp, state)?.to_bytes().len();
        // SAFETY: `size` is valid for a write when not NULL
        unsafe { write_out(size, n, "size") }?;
        Ok(Status::Ok)
    })
}

/// `fmi2SerializeFMUstate`: the bytes, padded with spaces to `size`.
///
/// # Safety
/// See the note above the entry points; `bytes` is valid for `size` bytes.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SerializeFMUstate(
    c: *mut c_void,
    state: *mut c_void,
    bytes: *mut c_char,
    size: usize,
) -> c_int {
    with_component(c, Call::SerializeFmuState, |comp| {
        let data = own_state(comp, state)?.to_bytes();
        if size < data.len() {
            return Err(Failure::error(format!(
                "serialisation buffer of {size} bytes is too small ({} needed)",
                data.len()
            )));
        }
        // SAFETY: `size` valid bytes (the master's obligation)
        let out = unsafe { slice_mut(bytes as *mut u8, size, "serializedState") }?;
        out[..data.len()].copy_from_slice(&data);
        out[data.len()..].iter_mut().for_each(|b| *b = b' ');
        Ok(Status::Ok)
    })
}

/// `fmi2DeSerializeFMUstate`: into `*state` when it is a state of this instance, else a new one.
///
/// # Safety
/// See the note above the entry points; `bytes` holds `size` bytes, `state` is valid for a read
/// and a write.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2DeSerializeFMUstate(
    c: *mut c_void,
    bytes: *const c_char,
    size: usize,
    state: *mut *mut c_void,
) -> c_int {
    with_component(c, Call::DeSerializeFmuState, |comp| {
        if state.is_null() {
            return Err(Failure::error("FMUstate is NULL"));
        }
        // SAFETY: `size` valid bytes (the master's obligation)
        let data = unsafe { slice(bytes as *const u8, size, "serializedState") }?;
        let snap = Snapshot::from_bytes(data).map_err(Failure::error)?;
        // SAFETY: non-null, valid by contract
        let current = unsafe { *state };
        if !current.is_null() && comp.states.contains(&(current as usize)) {
            *own_state(comp, current)? = snap;
        } else {
            let p = register_state(comp, snap);
            // SAFETY: as above
            unsafe { *state = p };
        }
        Ok(Status::Ok)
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
/// See the note above the entry points.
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
/// See the note above the entry points.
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
/// See the note above the entry points.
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
/// See the note above the entry points.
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
/// See the note above the entry points.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2CancelStep(c: *mut c_void) -> c_int {
    with_component(c, Call::CancelStep, |_| Ok(Status::Ok))
}

/// `fmi2GetStatus`: there is no pending step to report on.
///
/// # Safety
/// See the note above the entry points.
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
/// See the note above the entry points.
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
/// See the note above the entry points.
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
/// See the note above the entry points.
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
/// See the note above the entry points.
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
}
