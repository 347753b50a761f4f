//! The FMI 2.0 Co-Simulation C API (`fmi2Functions.h`), exported unmangled.
//!
//! Every entry point
//! * checks its pointers (NULL arrays with a nonzero length, unknown component or state
//!   handles) and returns `fmi2Error` with a message instead of dereferencing them;
//! * looks the component up in the registry of live instances, so a freed, foreign or garbage
//!   handle is refused (and `fmi2FreeInstance` twice is harmless); the registry holds
//!   addresses only, no model data: instances share nothing;
//! * runs inside `catch_unwind`, so a panic (a bug) becomes `fmi2Error` with a message and
//!   never unwinds into the master;
//! * reports failures through the master's logger, always with `"%s"` as the format string.
//!
//! # Safety
//! The master must pass pointers that are valid for the lengths it gives (as the standard
//! requires); what can be checked without that (NULL, handles) is checked.

#![allow(non_snake_case, clippy::missing_safety_doc)]

use std::collections::HashSet;
use std::ffi::{CStr, CString, c_char, c_int, c_void};
use std::panic::{AssertUnwindSafe, catch_unwind};
use std::path::PathBuf;
use std::sync::{Mutex, Once};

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

/// Run `f` on the live component `c`, logging failures; returns the FMI status.
fn with_component(
    c: *mut c_void,
    f: impl FnOnce(&mut Component) -> Result<Status, Failure>,
) -> c_int {
    if c.is_null() || !live().as_ref().is_some_and(|s| s.contains(&(c as usize))) {
        return ERROR;
    }
    // SAFETY: `c` is a live component created by fmi2Instantiate (checked above)
    let comp = unsafe { &mut *(c as *mut Component) };
    quiet_panics();
    let result = catch_unwind(AssertUnwindSafe(|| f(comp)));
    let comp = unsafe { &mut *(c as *mut Component) };
    let status = match result {
        Ok(Ok(s)) => s,
        Ok(Err(e)) => {
            comp.flush();
            comp.log(e.status, "logStatusError", &e.message);
            e.status
        }
        Err(p) => {
            let msg = format!(
                "internal error (a bug in RotorCrack, please report it): {}",
                panic_text(p.as_ref())
            );
            comp.instance.fail(msg.clone());
            comp.log(Status::Error, "logStatusError", &msg);
            Status::Error
        }
    };
    comp.flush();
    status as c_int
}

fn done(r: Result<(), Failure>) -> Result<Status, Failure> {
    r.map(|_| Status::Ok)
}

/// A slice from a C array, refusing NULL with a nonzero length.
unsafe fn slice<'a, T>(p: *const T, n: usize, what: &str) -> Result<&'a [T], Failure> {
    if n == 0 {
        return Ok(&[]);
    }
    if p.is_null() {
        return Err(Failure::error(format!("{what} is NULL with length {n}")));
    }
    // SAFETY: non-null; the master guarantees n valid elements
    Ok(unsafe { std::slice::from_raw_parts(p, n) })
}

unsafe fn slice_mut<'a, T>(p: *mut T, n: usize, what: &str) -> Result<&'a mut [T], Failure> {
    if n == 0 {
        return Ok(&mut []);
    }
    if p.is_null() {
        return Err(Failure::error(format!("{what} is NULL with length {n}")));
    }
    // SAFETY: non-null; the master guarantees n valid elements
    Ok(unsafe { std::slice::from_raw_parts_mut(p, n) })
}

unsafe fn text<'a>(p: *const c_char, what: &str) -> Result<&'a str, Failure> {
    if p.is_null() {
        return Err(Failure::error(format!("{what} is NULL")));
    }
    // SAFETY: non-null, NUL-terminated by contract
    unsafe { CStr::from_ptr(p) }
        .to_str()
        .map_err(|_| Failure::error(format!("{what} is not valid UTF-8")))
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

#[unsafe(no_mangle)]
pub extern "C" fn fmi2GetTypesPlatform() -> *const c_char {
    c"default".as_ptr()
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi2GetVersion() -> *const c_char {
    c"2.0".as_ptr()
}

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
            drop(unsafe { Box::from_raw(*s as *mut Snapshot) });
        }
        drop(comp);
    }));
}

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SetDebugLogging(
    c: *mut c_void,
    logging_on: c_int,
    n: usize,
    categories: *const *const c_char,
) -> c_int {
    with_component(c, |comp| {
        let names = unsafe { slice(categories, n, "categories") }?;
        let mut enabled = vec![n == 0; LOG_CATEGORIES.len()];
        for &p in names {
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

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SetupExperiment(
    c: *mut c_void,
    _tolerance_defined: c_int,
    _tolerance: f64,
    start_time: f64,
    stop_time_defined: c_int,
    stop_time: f64,
) -> c_int {
    with_component(c, |comp| {
        done(
            comp.instance
                .setup_experiment(start_time, (stop_time_defined != 0).then_some(stop_time)),
        )
    })
}

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2EnterInitializationMode(c: *mut c_void) -> c_int {
    with_component(c, |comp| done(comp.instance.enter_initialization()))
}

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2ExitInitializationMode(c: *mut c_void) -> c_int {
    with_component(c, |comp| done(comp.instance.exit_initialization()))
}

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2Terminate(c: *mut c_void) -> c_int {
    with_component(c, |comp| done(comp.instance.terminate()))
}

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2Reset(c: *mut c_void) -> c_int {
    with_component(c, |comp| {
        comp.instance.reset();
        comp.log(Status::Ok, "logEvents", "reset to the start values");
        Ok(Status::Ok)
    })
}

fn failing(comp: &mut Component, e: Failure) -> Failure {
    // a bad argument also puts the instance into the error state
    comp.instance.fail(e.message.clone());
    e
}

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetReal(
    c: *mut c_void,
    vr: *const u32,
    nvr: usize,
    value: *mut f64,
) -> c_int {
    with_component(c, |comp| {
        let vrs = unsafe { slice(vr, nvr, "vr") }.map_err(|e| failing(comp, e))?;
        let out = unsafe { slice_mut(value, nvr, "value") }.map_err(|e| failing(comp, e))?;
        comp.instance.get_reals(vrs, out)?;
        Ok(Status::Ok)
    })
}

/// The model has no Integer variables: an empty request succeeds, any reference is an error.
fn no_integers(comp: &mut Component, vrs: &[u32]) -> Result<Status, Failure> {
    match vrs.first() {
        None => Ok(Status::Ok),
        Some(v) => Err(comp.instance.fail(format!(
            "RotorCrack has no Integer variables (value reference {v})"
        ))),
    }
}

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetInteger(
    c: *mut c_void,
    vr: *const u32,
    nvr: usize,
    value: *mut c_int,
) -> c_int {
    with_component(c, |comp| {
        let vrs = unsafe { slice(vr, nvr, "vr") }.map_err(|e| failing(comp, e))?;
        let _ = unsafe { slice_mut(value, nvr, "value") }.map_err(|e| failing(comp, e))?;
        no_integers(comp, vrs)
    })
}

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetBoolean(
    c: *mut c_void,
    vr: *const u32,
    nvr: usize,
    value: *mut c_int,
) -> c_int {
    with_component(c, |comp| {
        let vrs = unsafe { slice(vr, nvr, "vr") }.map_err(|e| failing(comp, e))?;
        let out = unsafe { slice_mut(value, nvr, "value") }.map_err(|e| failing(comp, e))?;
        for (v, o) in vrs.iter().zip(out.iter_mut()) {
            *o = comp.instance.get_boolean(*v)? as c_int;
        }
        Ok(Status::Ok)
    })
}

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetString(
    c: *mut c_void,
    vr: *const u32,
    nvr: usize,
    value: *mut *const c_char,
) -> c_int {
    with_component(c, |comp| {
        let vrs = unsafe { slice(vr, nvr, "vr") }.map_err(|e| failing(comp, e))?;
        let out = unsafe { slice_mut(value, nvr, "value") }.map_err(|e| failing(comp, e))?;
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

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SetReal(
    c: *mut c_void,
    vr: *const u32,
    nvr: usize,
    value: *const f64,
) -> c_int {
    with_component(c, |comp| {
        let vrs = unsafe { slice(vr, nvr, "vr") }.map_err(|e| failing(comp, e))?;
        let vals = unsafe { slice(value, nvr, "value") }.map_err(|e| failing(comp, e))?;
        for (v, x) in vrs.iter().zip(vals) {
            comp.instance.set_real(*v, *x)?;
        }
        Ok(Status::Ok)
    })
}

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SetInteger(
    c: *mut c_void,
    vr: *const u32,
    nvr: usize,
    value: *const c_int,
) -> c_int {
    with_component(c, |comp| {
        let vrs = unsafe { slice(vr, nvr, "vr") }.map_err(|e| failing(comp, e))?;
        let _ = unsafe { slice(value, nvr, "value") }.map_err(|e| failing(comp, e))?;
        no_integers(comp, vrs)
    })
}

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SetBoolean(
    c: *mut c_void,
    vr: *const u32,
    nvr: usize,
    value: *const c_int,
) -> c_int {
    with_component(c, |comp| {
        let vrs = unsafe { slice(vr, nvr, "vr") }.map_err(|e| failing(comp, e))?;
        let vals = unsafe { slice(value, nvr, "value") }.map_err(|e| failing(comp, e))?;
        for (v, x) in vrs.iter().zip(vals) {
            comp.instance.set_boolean(*v, *x != 0)?;
        }
        Ok(Status::Ok)
    })
}

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SetString(
    c: *mut c_void,
    vr: *const u32,
    nvr: usize,
    value: *const *const c_char,
) -> c_int {
    with_component(c, |comp| {
        let vrs = unsafe { slice(vr, nvr, "vr") }.map_err(|e| failing(comp, e))?;
        let vals = unsafe { slice(value, nvr, "value") }.map_err(|e| failing(comp, e))?;
        for (v, p) in vrs.iter().zip(vals) {
            let s = unsafe { text(*p, "string value") }.map_err(|e| failing(comp, e))?;
            comp.instance.set_string(*v, s)?;
        }
        Ok(Status::Ok)
    })
}

fn own_state(comp: &Component, s: *mut c_void) -> Result<&'static mut Snapshot, Failure> {
    if s.is_null() {
        return Err(Failure::error("FMU state is NULL"));
    }
    if !comp.states.contains(&(s as usize)) {
        return Err(Failure::error(
            "FMU state was not created by this instance, or was freed",
        ));
    }
    // SAFETY: created by Box::into_raw below and still registered
    Ok(unsafe { &mut *(s as *mut Snapshot) })
}

fn register_state(comp: &mut Component, snap: Snapshot) -> *mut c_void {
    let p = Box::into_raw(Box::new(snap)) as *mut c_void;
    comp.states.insert(p as usize);
    p
}

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetFMUstate(c: *mut c_void, state: *mut *mut c_void) -> c_int {
    with_component(c, |comp| {
        if state.is_null() {
            return Err(failing(comp, Failure::error("FMUstate is NULL")));
        }
        let snap = comp.instance.snapshot()?;
        // SAFETY: non-null out-pointer
        let current = unsafe { *state };
        if current.is_null() {
            let p = register_state(comp, snap);
            unsafe { *state = p };
        } else {
            let s = own_state(comp, current).map_err(|e| failing(comp, e))?;
            *s = snap;
        }
        Ok(Status::Ok)
    })
}

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SetFMUstate(c: *mut c_void, state: *mut c_void) -> c_int {
    with_component(c, |comp| {
        let s = own_state(comp, state)
            .map_err(|e| failing(comp, e))?
            .clone();
        done(comp.instance.restore(&s))
    })
}

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2FreeFMUstate(c: *mut c_void, state: *mut *mut c_void) -> c_int {
    with_component(c, |comp| {
        if state.is_null() {
            return Err(failing(comp, Failure::error("FMUstate is NULL")));
        }
        let current = unsafe { *state };
        if current.is_null() {
            return Ok(Status::Ok);
        }
        own_state(comp, current).map_err(|e| failing(comp, e))?;
        comp.states.remove(&(current as usize));
        drop(unsafe { Box::from_raw(current as *mut Snapshot) });
        unsafe { *state = std::ptr::null_mut() };
        Ok(Status::Ok)
    })
}

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SerializedFMUstateSize(
    c: *mut c_void,
    state: *mut c_void,
    size: *mut usize,
) -> c_int {
    with_component(c, |comp| {
        let s = own_state(comp, state).map_err(|e| failing(comp, e))?;
        if size.is_null() {
            return Err(failing(comp, Failure::error("size is NULL")));
        }
        unsafe { *size = s.to_bytes().len() };
        Ok(Status::Ok)
    })
}

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SerializeFMUstate(
    c: *mut c_void,
    state: *mut c_void,
    bytes: *mut c_char,
    size: usize,
) -> c_int {
    with_component(c, |comp| {
        let data = own_state(comp, state)
            .map_err(|e| failing(comp, e))?
            .to_bytes();
        if size < data.len() {
            return Err(failing(
                comp,
                Failure::error(format!(
                    "serialisation buffer of {size} bytes is too small ({} needed)",
                    data.len()
                )),
            ));
        }
        let out = unsafe { slice_mut(bytes as *mut u8, size, "serializedState") }
            .map_err(|e| failing(comp, e))?;
        out[..data.len()].copy_from_slice(&data);
        out[data.len()..].iter_mut().for_each(|b| *b = b' ');
        Ok(Status::Ok)
    })
}

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2DeSerializeFMUstate(
    c: *mut c_void,
    bytes: *const c_char,
    size: usize,
    state: *mut *mut c_void,
) -> c_int {
    with_component(c, |comp| {
        if state.is_null() {
            return Err(failing(comp, Failure::error("FMUstate is NULL")));
        }
        let data = unsafe { slice(bytes as *const u8, size, "serializedState") }
            .map_err(|e| failing(comp, e))?;
        let snap = Snapshot::from_bytes(data).map_err(|e| failing(comp, Failure::error(e)))?;
        let current = unsafe { *state };
        if !current.is_null() && comp.states.contains(&(current as usize)) {
            *own_state(comp, current)? = snap;
        } else {
            let p = register_state(comp, snap);
            unsafe { *state = p };
        }
        Ok(Status::Ok)
    })
}

/// A function the FMU does not provide: `fmi2Error` with a message, the instance unchanged.
fn not_provided(c: *mut c_void, what: &'static str) -> c_int {
    with_component(c, |_| Err(Failure::error(what)))
}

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
        "fmi2GetDirectionalDerivative: RotorCrack provides no directional derivatives \
         (providesDirectionalDerivative=\"false\")",
    )
}

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SetRealInputDerivatives(
    c: *mut c_void,
    vr: *const u32,
    nvr: usize,
    order: *const c_int,
    value: *const f64,
) -> c_int {
    with_component(c, |comp| {
        let vrs = unsafe { slice(vr, nvr, "vr") }.map_err(|e| failing(comp, e))?;
        let orders = unsafe { slice(order, nvr, "order") }.map_err(|e| failing(comp, e))?;
        let vals = unsafe { slice(value, nvr, "value") }.map_err(|e| failing(comp, e))?;
        for ((v, o), x) in vrs.iter().zip(orders).zip(vals) {
            comp.instance.set_input_derivative(*v, *o, *x)?;
        }
        Ok(Status::Ok)
    })
}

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
        "fmi2GetRealOutputDerivatives: RotorCrack provides no output derivatives \
         (maxOutputDerivativeOrder=\"0\")",
    )
}

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2DoStep(
    c: *mut c_void,
    current_communication_point: f64,
    communication_step_size: f64,
    _no_set_fmu_state_prior: c_int,
) -> c_int {
    with_component(c, |comp| {
        done(
            comp.instance
                .do_step(current_communication_point, communication_step_size),
        )
    })
}

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2CancelStep(c: *mut c_void) -> c_int {
    not_provided(
        c,
        "fmi2CancelStep: fmi2DoStep never returns fmi2Pending (canRunAsynchronuously=\"false\")",
    )
}

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetStatus(c: *mut c_void, _kind: c_int, _value: *mut c_int) -> c_int {
    not_provided(
        c,
        "fmi2GetStatus: there is no pending step to report on (fmi2DoStep is synchronous)",
    )
}

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetRealStatus(c: *mut c_void, kind: c_int, value: *mut f64) -> c_int {
    with_component(c, |comp| {
        if kind != LAST_SUCCESSFUL_TIME {
            return Err(Failure::error(format!(
                "fmi2GetRealStatus: only fmi2LastSuccessfulTime ({LAST_SUCCESSFUL_TIME}) is a Real status, not {kind}"
            )));
        }
        if value.is_null() {
            return Err(Failure::error("fmi2GetRealStatus: value is NULL"));
        }
        unsafe { *value = comp.instance.time_s() };
        Ok(Status::Ok)
    })
}

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetIntegerStatus(
    c: *mut c_void,
    _kind: c_int,
    _value: *mut c_int,
) -> c_int {
    not_provided(c, "fmi2GetIntegerStatus: FMI 2.0 defines no Integer status")
}

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetBooleanStatus(
    c: *mut c_void,
    kind: c_int,
    value: *mut c_int,
) -> c_int {
    with_component(c, |comp| {
        if kind != TERMINATED {
            return Err(Failure::error(format!(
                "fmi2GetBooleanStatus: only fmi2Terminated ({TERMINATED}) is a Boolean status, not {kind}"
            )));
        }
        if value.is_null() {
            return Err(Failure::error("fmi2GetBooleanStatus: value is NULL"));
        }
        // the FMU never asks the master to stop
        unsafe { *value = (comp.instance.mode() == Mode::Terminated) as c_int };
        Ok(Status::Ok)
    })
}

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetStringStatus(
    c: *mut c_void,
    _kind: c_int,
    _value: *mut *const c_char,
) -> c_int {
    not_provided(
        c,
        "fmi2GetStringStatus: there is no pending step to describe (fmi2DoStep is synchronous)",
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
