//! The C entry points of the FMU: two thin ABI layers over one state machine.
//!
//! * [`fmi2`]: the FMI 2.0 Co-Simulation API (`fmi2Functions.h`);
//! * [`fmi3`]: the FMI 3.0 Co-Simulation API (`fmi3Functions.h`), every function of the header
//!   exported, the ones this FMU does not provide answering `fmi3Error` with the reason.
//!
//! Both go through this module's one wrapper, `with_instance`, so every entry point that acts
//! on an instance
//! * is checked against the calling-sequence table ([`crate::calling_sequence`]) before it runs, which
//!   also maps every outcome to its status;
//! * checks its pointers (NULL arrays with a nonzero length, unknown component or state
//!   handles) and returns an error status with a message instead of dereferencing them;
//! * looks the component up in the registry of live instances, so a freed, foreign or garbage
//!   handle is refused (and freeing twice is harmless), as is an instance of the other FMI
//!   version; the registry holds addresses only, no model data: instances share nothing;
//! * runs inside `catch_unwind`, so a panic (a bug) becomes a fatal status with a message and
//!   never unwinds into the master;
//! * reports failures through the master's logger (FMI 2.0: always with `"%s"` as the format
//!   string; FMI 3.0: the message itself).
//!
//! The status codes of the two versions are the same numbers (OK 0, Warning 1, Discard 2,
//! Error 3, Fatal 4), so [`Status`] serves both.
//!
//! # Safety
//! The master must pass pointers that are valid for the lengths it gives (as the standard
//! requires); what can be checked without that (NULL, handles) is checked.

#![allow(non_snake_case)]

use std::collections::HashSet;
use std::ffi::{CStr, CString, c_char, c_int, c_void};
use std::panic::{AssertUnwindSafe, catch_unwind};
use std::sync::{Mutex, Once};

use crate::calling_sequence::{Abi, Call};
use crate::instance::Instance;
use crate::instance::snapshot::Snapshot;
use crate::status::{Failure, Status};
use crate::variables::LOG_CATEGORIES;

pub mod fmi2;
pub mod fmi3;

pub use fmi2::*;
pub use fmi3::*;

/// The FMI 2.0 logger (`fmi2CallbackLogger`, variadic).
pub type Logger2 =
    unsafe extern "C" fn(*mut c_void, *const c_char, c_int, *const c_char, *const c_char, ...);

/// The FMI 3.0 logger (`fmi3LogMessageCallback`): environment, status, category, message.
pub type Logger3 = unsafe extern "C" fn(*mut c_void, c_int, *const c_char, *const c_char);

/// The master's logger of an instance, of either FMI version.
#[derive(Clone, Copy)]
pub(crate) enum Logger {
    Fmi2(Logger2),
    Fmi3(Logger3),
}

pub(crate) const ERROR: c_int = Status::Error as c_int;

/// Where an instance's messages go: the master's logger callback, with what the master asked
/// to hear (made before the instance, so that a refused instantiation is logged too).
pub(crate) struct LogSink {
    pub(crate) logger: Option<Logger>,
    pub(crate) env: *mut c_void,
    pub(crate) logging_on: bool,
    pub(crate) categories: Vec<bool>,
    pub(crate) name: CString,
}

impl LogSink {
    /// A sink for the instance `name`, every category on.
    pub(crate) fn new(
        logger: Option<Logger>,
        env: *mut c_void,
        logging_on: bool,
        name: &str,
    ) -> Self {
        Self {
            logger,
            env,
            logging_on,
            categories: vec![true; LOG_CATEGORIES.len()],
            name: c_text(name),
        }
    }

    /// Send one message to the master, if its category is on (errors always are).
    pub(crate) fn write(&self, status: Status, category: &str, message: &str) {
        let Some(logger) = self.logger else { return };
        let index = LOG_CATEGORIES.iter().position(|(n, _)| *n == category);
        let enabled = status >= Status::Error
            || (self.logging_on && index.is_none_or(|i| self.categories[i]));
        if !enabled {
            return;
        }
        let (cat, msg) = (c_text(category), c_text(message));
        match logger {
            // SAFETY: the logger is the master's callback; "%s" consumes exactly one string
            Logger::Fmi2(logger) => unsafe {
                logger(
                    self.env,
                    self.name.as_ptr(),
                    status as c_int,
                    cat.as_ptr(),
                    c"%s".as_ptr(),
                    msg.as_ptr(),
                );
            },
            // SAFETY: the logger is the master's callback, given two NUL-terminated strings
            Logger::Fmi3(logger) => unsafe {
                logger(self.env, status as c_int, cat.as_ptr(), msg.as_ptr());
            },
        }
    }
}

pub(crate) struct Component {
    pub(crate) instance: Instance,
    /// which FMI version's entry points created the instance (and may act on it)
    pub(crate) abi: Abi,
    pub(crate) sink: LogSink,
    /// strings handed out by the string getter (valid until the next call)
    pub(crate) strings: Vec<CString>,
    /// FMU states created by this instance
    pub(crate) states: HashSet<usize>,
}

/// Addresses of live components.
static LIVE: Mutex<Option<HashSet<usize>>> = Mutex::new(None);

pub(crate) fn live() -> std::sync::MutexGuard<'static, Option<HashSet<usize>>> {
    LIVE.lock().unwrap_or_else(|e| e.into_inner())
}

pub(crate) fn quiet_panics() {
    static HOOK: Once = Once::new();
    HOOK.call_once(|| {
        // panics are caught and reported through the logger; do not also print them
        std::panic::set_hook(Box::new(|_| {}));
    });
}

pub(crate) fn c_text(s: &str) -> CString {
    CString::new(s.replace('\0', " ")).expect("NUL removed")
}

impl Component {
    /// A new component of `instance`, created through `abi`, logging to `sink`.
    pub(crate) fn new(instance: Instance, abi: Abi, sink: LogSink) -> Box<Self> {
        Box::new(Self {
            instance,
            abi,
            sink,
            strings: Vec::new(),
            states: HashSet::new(),
        })
    }

    pub(crate) fn log(&self, status: Status, category: &str, message: &str) {
        self.sink.write(status, category, message);
    }

    pub(crate) fn flush(&mut self) {
        for (status, category, message) in std::mem::take(&mut self.instance.log) {
            self.log(status, category, &message);
        }
    }
}

pub(crate) fn panic_text(p: &(dyn std::any::Any + Send)) -> String {
    p.downcast_ref::<String>()
        .cloned()
        .or_else(|| p.downcast_ref::<&str>().map(|s| s.to_string()))
        .unwrap_or_else(|| "unknown panic".into())
}

/// Run `f` on the live component `c` as the entry point `name` of FMI version `abi`, which the
/// calling-sequence table ([`crate::calling_sequence`]) knows as `call`: the handle is looked up in the
/// registry (and must belong to an instance of that version), the call checked against the
/// table before `f` runs, a panic inside caught, and the outcome mapped to the FMI status in
/// one place:
///
/// * `Ok(status)`: that status (OK or Warning);
/// * `Err(failure)` with Error: logged, and the instance enters the error state (the
///   standard: "the simulation cannot be continued with this FMU instance");
/// * `Err(failure)` with Discard: logged; the instance chose its state (stepFailed);
/// * a caught panic (a bug): logged, Fatal, and the instance accepts nothing but free.
pub(crate) fn with_instance(
    c: *mut c_void,
    abi: Abi,
    call: Call,
    name: &'static str,
    f: impl FnOnce(&mut Component) -> Result<Status, Failure>,
) -> c_int {
    if c.is_null() || !live().as_ref().is_some_and(|s| s.contains(&(c as usize))) {
        return ERROR;
    }
    // SAFETY: `c` is a live component created by an instantiate function (checked above) and
    // the master calls one instance from one thread at a time (FMI 2.0 section 2.1.5, FMI 3.0
    // section 2.2.1)
    let comp = unsafe { &mut *(c as *mut Component) };
    if comp.abi != abi {
        let why = format!(
            "{name}: the instance was created through the FMI {} entry points and takes only \
             those",
            comp.abi.version()
        );
        comp.log(Status::Error, "logStatusError", &why);
        return ERROR;
    }
    quiet_panics();
    let result = catch_unwind(AssertUnwindSafe(|| {
        comp.instance.check(call, name)?;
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
                "{name}: internal error (a bug in RotorCrack, please report it): {}; the instance \
                 can only be freed",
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

pub(crate) fn done(r: Result<(), Failure>) -> Result<Status, Failure> {
    r.map(|_| Status::Ok)
}

/// A slice from a C array, refusing NULL with a nonzero length.
///
/// # Safety
/// `p` must point to `n` valid elements when it is not NULL (the master's obligation).
pub(crate) unsafe fn slice<'a, T>(p: *const T, n: usize, what: &str) -> Result<&'a [T], Failure> {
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
pub(crate) unsafe fn slice_mut<'a, T>(
    p: *mut T,
    n: usize,
    what: &str,
) -> Result<&'a mut [T], Failure> {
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
pub(crate) unsafe fn set_arrays<'a, T>(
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
pub(crate) unsafe fn get_arrays<'a, T>(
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
pub(crate) unsafe fn text<'a>(p: *const c_char, what: &str) -> Result<&'a str, Failure> {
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
pub(crate) unsafe fn write_out<T>(p: *mut T, value: T, what: &str) -> Result<(), Failure> {
    if p.is_null() {
        return Err(Failure::error(format!("{what} is NULL")));
    }
    // SAFETY: non-null; valid by contract
    unsafe { p.write(value) };
    Ok(())
}

/// The snapshot behind an FMU state handle of this instance, borrowed for as long as the
/// instance is: the instance owns its states (it frees them with itself), so a state cannot
/// outlive the borrow of its instance.
pub(crate) fn own_state(comp: &mut Component, s: *mut c_void) -> Result<&mut Snapshot, Failure> {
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

pub(crate) fn register_state(comp: &mut Component, snap: Snapshot) -> *mut c_void {
    let p = Box::into_raw(Box::new(snap)) as *mut c_void;
    comp.states.insert(p as usize);
    p
}

/// Free the live instance `c` of FMI version `abi`, with every FMU state it made; NULL,
/// foreign, freed and other-version handles are ignored.
pub(crate) fn free_instance(c: *mut c_void, abi: Abi) {
    if c.is_null() {
        return;
    }
    let mut registry = live();
    let Some(set) = registry.as_mut() else { return };
    if !set.contains(&(c as usize)) {
        return; // not ours, or freed already: nothing to do
    }
    // SAFETY: a live component (checked above, under the registry's lock)
    if unsafe { &*(c as *const Component) }.abi != abi {
        return; // the other version's free function owns it
    }
    set.remove(&(c as usize));
    drop(registry);
    let _ = catch_unwind(AssertUnwindSafe(|| {
        // SAFETY: `c` was created by Box::into_raw at instantiation and is removed from the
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

/// Get the FMU state: a new one when `*state` is NULL, else the given one overwritten.
///
/// # Safety
/// `state` is NULL or valid for a read and a write.
pub(crate) unsafe fn get_state(
    comp: &mut Component,
    state: *mut *mut c_void,
) -> Result<Status, Failure> {
    if state.is_null() {
        return Err(Failure::error("FMUState is NULL"));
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
}

/// Restore the FMU state `state` (a handle of this instance).
pub(crate) fn set_state(comp: &mut Component, state: *mut c_void) -> Result<Status, Failure> {
    let s = own_state(comp, state)?.clone();
    done(comp.instance.restore(&s))
}

/// Free the FMU state `*state` and set it to NULL; a NULL `*state` is a no-op.
///
/// # Safety
/// `state` is NULL or valid for a read and a write.
pub(crate) unsafe fn free_state(
    comp: &mut Component,
    state: *mut *mut c_void,
) -> Result<Status, Failure> {
    if state.is_null() {
        return Err(Failure::error("FMUState is NULL"));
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
}

/// The size of the serialised FMU state.
///
/// # Safety
/// `size` is NULL or valid for a write.
pub(crate) unsafe fn serialized_size(
    comp: &mut Component,
    state: *mut c_void,
    size: *mut usize,
) -> Result<Status, Failure> {
    let n = own_state(comp, state)?.to_bytes().len();
    // SAFETY: forwarded
    unsafe { write_out(size, n, "size") }?;
    Ok(Status::Ok)
}

/// Serialise the FMU state into `bytes[size]`, padded with spaces.
///
/// # Safety
/// `bytes` is NULL or valid for `size` bytes.
pub(crate) unsafe fn serialize(
    comp: &mut Component,
    state: *mut c_void,
    bytes: *mut u8,
    size: usize,
) -> Result<Status, Failure> {
    let data = own_state(comp, state)?.to_bytes();
    if size < data.len() {
        return Err(Failure::error(format!(
            "serialisation buffer of {size} bytes is too small ({} needed)",
            data.len()
        )));
    }
    // SAFETY: `size` valid bytes (the master's obligation)
    let out = unsafe { slice_mut(bytes, size, "serializedState") }?;
    out[..data.len()].copy_from_slice(&data);
    out[data.len()..].iter_mut().for_each(|b| *b = b' ');
    Ok(Status::Ok)
}

/// Deserialise `bytes[size]` into `*state` when it is a state of this instance, else into a
/// new one.
///
/// # Safety
/// `bytes` is NULL or holds `size` bytes; `state` is NULL or valid for a read and a write.
pub(crate) unsafe fn deserialize(
    comp: &mut Component,
    bytes: *const u8,
    size: usize,
    state: *mut *mut c_void,
) -> Result<Status, Failure> {
    if state.is_null() {
        return Err(Failure::error("FMUState is NULL"));
    }
    // SAFETY: `size` valid bytes (the master's obligation)
    let data = unsafe { slice(bytes, size, "serializedState") }?;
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
}

/// The debug-logging switch and categories (`nCategories = 0`: all of them).
///
/// # Safety
/// `categories` is NULL or holds `n` NUL-terminated strings.
pub(crate) unsafe fn set_debug_logging(
    comp: &mut Component,
    logging_on: bool,
    n: usize,
    categories: *const *const c_char,
) -> Result<Status, Failure> {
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
    comp.sink.logging_on = logging_on;
    comp.sink.categories = enabled;
    Ok(Status::Ok)
}

/// String getter of both versions: the strings stay valid until the next call on the instance.
pub(crate) fn get_strings(
    comp: &mut Component,
    vrs: &[u32],
    out: &mut [*const c_char],
) -> Result<Status, Failure> {
    let mut strings = Vec::with_capacity(vrs.len());
    for v in vrs {
        strings.push(c_text(&comp.instance.get_string(*v)?));
    }
    for (o, s) in out.iter_mut().zip(&strings) {
        *o = s.as_ptr();
    }
    comp.strings = strings;
    Ok(Status::Ok)
}

/// String setter of both versions.
///
/// # Safety
/// Each value is NULL or a NUL-terminated string.
pub(crate) unsafe fn set_strings(
    comp: &mut Component,
    vrs: &[u32],
    values: &[*const c_char],
) -> Result<Status, Failure> {
    for (v, p) in vrs.iter().zip(values) {
        // SAFETY: NULL or NUL-terminated (the master's obligation)
        let s = unsafe { text(*p, "string value") }?;
        comp.instance.set_string(*v, s)?;
    }
    Ok(Status::Ok)
}

/// Register a new component (Box) as live and return its handle.
pub(crate) fn register_instance(comp: Box<Component>) -> *mut c_void {
    let ptr = Box::into_raw(comp) as *mut c_void;
    live().get_or_insert_with(HashSet::new).insert(ptr as usize);
    ptr
}

/// Setters and getters of a type the model has none of: an empty request succeeds, any
/// reference is an error.
pub(crate) fn none_of(type_name: &str, vrs: &[u32]) -> Result<Status, Failure> {
    match vrs.first() {
        None => Ok(Status::Ok),
        Some(v) => Err(Failure::error(format!(
            "RotorCrack has no {type_name} variables (value reference {v})"
        ))),
    }
}
