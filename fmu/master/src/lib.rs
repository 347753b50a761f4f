//! # fmi-master
//!
//! A small FMI 2.0 Co-Simulation importer: [`Fmu::open`] unpacks an `.fmu` into a temporary
//! folder and reads its `modelDescription.xml`; [`Fmu::instantiate`] loads the binary of the
//! platform it runs on (`binaries/linux64/<id>.so`, `binaries/win64/<id>.dll`,
//! `binaries/darwin64/<id>.dylib`; see [`binary_folder`]) with libloading and returns a [`Slave`]
//! whose methods are the FMI calls, each turning a status above `fmi2Warning` into an
//! [`enum@Error`] that carries the messages the FMU logged. Any FMI 2.0 CS FMU works, not only
//! ours. [`Fmu::instantiate_library`] loads a binary named by path instead (FMI 2.0 has no
//! folder name for ARM Linux; the FMI 3.0 one, `aarch64-linux`, is where ours sits).
//!
//! The FMU's logger is variadic in C; stable Rust cannot define a variadic function, so the
//! callback given to the FMU takes the format and its first argument as fixed parameters. The
//! calling conventions this master is built for pass a variadic argument where the same fixed
//! one would go (x86-64 System V and AArch64 Linux in registers, Windows x64 in the same
//! register or stack slot); Apple's ARM64 convention does not (variadics go on the stack), so
//! there the message is shown unexpanded. It expands a message without conversions, or with
//! one `%s` or `%d`/`%i`/`%u`; other formats are kept as they are, marked "(unformatted)".

use std::collections::HashMap;
use std::ffi::{CStr, CString, c_char, c_int, c_void};
use std::path::{Path, PathBuf};
use std::sync::{Arc, Mutex};

use libloading::Library;
use thiserror::Error;

/// What can go wrong.
#[derive(Debug, Error)]
pub enum Error {
    /// Reading or unpacking the archive.
    #[error("{path}: {message}")]
    Archive {
        /// The .fmu.
        path: String,
        /// Why.
        message: String,
    },
    /// The model description is missing something or is not FMI 2.0 CS.
    #[error("modelDescription.xml: {0}")]
    Description(String),
    /// The binary or a function in it.
    #[error("binary {path}: {message}")]
    Binary {
        /// The shared library.
        path: String,
        /// Why.
        message: String,
    },
    /// A call returned a status above fmi2Warning.
    #[error("{call} returned {status}{}", if .log.is_empty() { String::new() } else { format!(": {}", .log.join("; ")) })]
    Call {
        /// The FMI function.
        call: &'static str,
        /// Status name.
        status: &'static str,
        /// Messages the FMU logged during the call.
        log: Vec<String>,
    },
    /// A variable name that the model does not have, or a value of the wrong type.
    #[error("{0}")]
    Variable(String),
}

/// Result alias.
pub type Result<T> = std::result::Result<T, Error>;

/// Type of a scalar variable.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum VarType {
    /// Real.
    Real,
    /// Integer or Enumeration.
    Integer,
    /// Boolean.
    Boolean,
    /// String.
    String,
}

/// One scalar variable of the model description.
#[derive(Debug, Clone)]
pub struct Variable {
    /// Name.
    pub name: String,
    /// Value reference.
    pub vr: u32,
    /// Type.
    pub kind: VarType,
    /// `parameter`, `input`, `output`, `local`, …
    pub causality: String,
    /// Declared unit, if any.
    pub unit: Option<String>,
}

/// What the master needs from `modelDescription.xml`.
#[derive(Debug, Clone)]
pub struct ModelDescription {
    /// `guid`.
    pub guid: String,
    /// `modelName`.
    pub model_name: String,
    /// `CoSimulation/@modelIdentifier`.
    pub model_identifier: String,
    /// Variables in file order.
    pub variables: Vec<Variable>,
    /// `DefaultExperiment` (start, stop, step), where given.
    pub default_experiment: (Option<f64>, Option<f64>, Option<f64>),
}

impl ModelDescription {
    /// Parse the text of a `modelDescription.xml`.
    pub fn parse(text: &str) -> Result<Self> {
        let doc =
            roxmltree::Document::parse(text).map_err(|e| Error::Description(e.to_string()))?;
        let root = doc.root_element();
        if root.attribute("fmiVersion") != Some("2.0") {
            return Err(Error::Description(format!(
                "fmiVersion is {:?}; this master runs FMI 2.0",
                root.attribute("fmiVersion")
            )));
        }
        let cs = root
            .children()
            .find(|n| n.has_tag_name("CoSimulation"))
            .ok_or_else(|| {
                Error::Description("no CoSimulation element: not a co-simulation FMU".into())
            })?;
        let attr = |n: roxmltree::Node, a: &str| n.attribute(a).map(str::to_string);
        let mut variables = Vec::new();
        if let Some(mv) = root.children().find(|n| n.has_tag_name("ModelVariables")) {
            for sv in mv.children().filter(|n| n.has_tag_name("ScalarVariable")) {
                let name = attr(sv, "name")
                    .ok_or_else(|| Error::Description("a variable without name".into()))?;
                let vr = attr(sv, "valueReference")
                    .and_then(|v| v.parse().ok())
                    .ok_or_else(|| {
                        Error::Description(format!("{name}: no valid valueReference"))
                    })?;
                let ty = sv
                    .children()
                    .find(|n| n.is_element())
                    .ok_or_else(|| Error::Description(format!("{name}: no type element")))?;
                let kind = match ty.tag_name().name() {
                    "Real" => VarType::Real,
                    "Integer" | "Enumeration" => VarType::Integer,
                    "Boolean" => VarType::Boolean,
                    "String" => VarType::String,
                    other => {
                        return Err(Error::Description(format!("{name}: unknown type {other}")));
                    }
                };
                variables.push(Variable {
                    name,
                    vr,
                    kind,
                    causality: attr(sv, "causality").unwrap_or_else(|| "local".into()),
                    unit: attr(ty, "unit"),
                });
            }
        }
        let de = root
            .children()
            .find(|n| n.has_tag_name("DefaultExperiment"));
        let num = |a: &str| de.and_then(|d| d.attribute(a)).and_then(|v| v.parse().ok());
        Ok(Self {
            guid: attr(root, "guid").ok_or_else(|| Error::Description("no guid".into()))?,
            model_name: attr(root, "modelName").unwrap_or_default(),
            model_identifier: attr(cs, "modelIdentifier")
                .ok_or_else(|| Error::Description("CoSimulation has no modelIdentifier".into()))?,
            variables,
            default_experiment: (num("startTime"), num("stopTime"), num("stepSize")),
        })
    }

    /// The variable called `name`.
    pub fn variable(&self, name: &str) -> Result<&Variable> {
        self.variables
            .iter()
            .find(|v| v.name == name)
            .ok_or_else(|| Error::Variable(format!("the model has no variable named {name:?}")))
    }
}

type LoggerFn =
    unsafe extern "C" fn(*mut c_void, *const c_char, c_int, *const c_char, *const c_char, usize);

#[repr(C)]
struct CallbackFunctions {
    logger: Option<LoggerFn>,
    allocate_memory: Option<unsafe extern "C" fn(usize, usize) -> *mut c_void>,
    free_memory: Option<unsafe extern "C" fn(*mut c_void)>,
    step_finished: Option<unsafe extern "C" fn(*mut c_void, c_int)>,
    component_environment: *mut c_void,
}

unsafe extern "C" {
    fn calloc(n: usize, size: usize) -> *mut c_void;
    fn free(p: *mut c_void);
}

/// Memory for FMUs that use the master's allocator: zeroed memory from the C library.
unsafe extern "C" fn calloc_cb(n: usize, size: usize) -> *mut c_void {
    unsafe { calloc(n, size) }
}

unsafe extern "C" fn free_cb(p: *mut c_void) {
    unsafe { free(p) }
}

/// Messages logged by the FMU, shared with the logger callback.
type LogSink = Arc<Mutex<Vec<String>>>;

unsafe extern "C" fn logger_cb(
    env: *mut c_void,
    instance: *const c_char,
    status: c_int,
    category: *const c_char,
    message: *const c_char,
    arg0: usize,
) {
    let text = |p: *const c_char| {
        if p.is_null() {
            String::new()
        } else {
            unsafe { CStr::from_ptr(p) }.to_string_lossy().into_owned()
        }
    };
    let fmt = text(message);
    let conversions: Vec<&str> = fmt
        .match_indices('%')
        .map(|(i, _)| &fmt[i..(i + 2).min(fmt.len())])
        .collect();
    let body = match conversions.as_slice() {
        [] => fmt.clone(),
        ["%s"] => fmt.replacen("%s", &text(arg0 as *const c_char), 1),
        [c @ ("%d" | "%i" | "%u")] => fmt.replacen(c, &(arg0 as i32).to_string(), 1),
        _ => format!("{fmt} (unformatted)"),
    };
    let line = format!(
        "[{}] {} {}: {body}",
        ["ok", "warning", "discard", "error", "fatal", "pending"]
            .get(status as usize)
            .unwrap_or(&"?"),
        text(instance),
        text(category)
    );
    if !env.is_null() {
        // SAFETY: env is the Arc<Mutex<..>> pointer given at instantiation, alive as long as the slave
        let sink = unsafe { &*(env as *const Mutex<Vec<String>>) };
        sink.lock().unwrap_or_else(|e| e.into_inner()).push(line);
    }
}

macro_rules! functions {
    ($($field:ident : $name:literal => $ty:ty;)*) => {
        #[allow(non_snake_case)]
        struct Functions { $($field: $ty,)* }
        impl Functions {
            fn load(lib: &Library, path: &Path) -> Result<Self> {
                Ok(Self { $($field: unsafe {
                    *lib.get::<$ty>($name.as_bytes()).map_err(|e| Error::Binary {
                        path: path.display().to_string(),
                        message: format!("{}: {e}", $name),
                    })?
                },)* })
            }
        }
    };
}

type Comp = *mut c_void;
functions! {
    instantiate: "fmi2Instantiate" => unsafe extern "C" fn(*const c_char, c_int, *const c_char, *const c_char, *const CallbackFunctions, c_int, c_int) -> Comp;
    free_instance: "fmi2FreeInstance" => unsafe extern "C" fn(Comp);
    setup_experiment: "fmi2SetupExperiment" => unsafe extern "C" fn(Comp, c_int, f64, f64, c_int, f64) -> c_int;
    enter_init: "fmi2EnterInitializationMode" => unsafe extern "C" fn(Comp) -> c_int;
    exit_init: "fmi2ExitInitializationMode" => unsafe extern "C" fn(Comp) -> c_int;
    terminate: "fmi2Terminate" => unsafe extern "C" fn(Comp) -> c_int;
    reset: "fmi2Reset" => unsafe extern "C" fn(Comp) -> c_int;
    get_real: "fmi2GetReal" => unsafe extern "C" fn(Comp, *const u32, usize, *mut f64) -> c_int;
    set_real: "fmi2SetReal" => unsafe extern "C" fn(Comp, *const u32, usize, *const f64) -> c_int;
    get_integer: "fmi2GetInteger" => unsafe extern "C" fn(Comp, *const u32, usize, *mut c_int) -> c_int;
    set_integer: "fmi2SetInteger" => unsafe extern "C" fn(Comp, *const u32, usize, *const c_int) -> c_int;
    get_boolean: "fmi2GetBoolean" => unsafe extern "C" fn(Comp, *const u32, usize, *mut c_int) -> c_int;
    set_boolean: "fmi2SetBoolean" => unsafe extern "C" fn(Comp, *const u32, usize, *const c_int) -> c_int;
    set_string: "fmi2SetString" => unsafe extern "C" fn(Comp, *const u32, usize, *const *const c_char) -> c_int;
    do_step: "fmi2DoStep" => unsafe extern "C" fn(Comp, f64, f64, c_int) -> c_int;
}

/// An unpacked FMU with its model description.
pub struct Fmu {
    dir: tempfile::TempDir,
    /// The parsed model description.
    pub description: ModelDescription,
}

impl Fmu {
    /// Unpack `path` (an `.fmu` zip archive) and read its model description.
    pub fn open(path: &Path) -> Result<Self> {
        let archive_err = |m: String| Error::Archive {
            path: path.display().to_string(),
            message: m,
        };
        let file = std::fs::File::open(path).map_err(|e| archive_err(e.to_string()))?;
        let mut zip = zip::ZipArchive::new(file)
            .map_err(|e| archive_err(format!("not a zip archive: {e}")))?;
        let dir = tempfile::Builder::new()
            .prefix("fmu-")
            .tempdir()
            .map_err(|e| archive_err(e.to_string()))?;
        zip.extract(dir.path())
            .map_err(|e| archive_err(format!("cannot unpack: {e}")))?;
        let md = std::fs::read_to_string(dir.path().join("modelDescription.xml"))
            .map_err(|e| archive_err(format!("modelDescription.xml: {e}")))?;
        let description = ModelDescription::parse(&md)?;
        Ok(Self { dir, description })
    }

    /// Folder the FMU was unpacked into.
    pub fn directory(&self) -> &Path {
        self.dir.path()
    }

    /// Load the binary of this platform ([`binary_folder`]) and instantiate one co-simulation
    /// slave.
    pub fn instantiate(&self, instance_name: &str, logging_on: bool) -> Result<Slave> {
        let Some((folder, extension)) = binary_folder() else {
            return Err(Error::Binary {
                path: self.dir.path().join("binaries").display().to_string(),
                message: "FMI 2.0 names no binaries/ folder for this platform; give the \
                          library's path (Fmu::instantiate_library)"
                    .into(),
            });
        };
        let so = self
            .dir
            .path()
            .join("binaries")
            .join(folder)
            .join(format!("{}.{extension}", self.description.model_identifier));
        self.instantiate_library(instance_name, logging_on, &so)
    }

    /// Load the FMU binary at `so` (any path) and instantiate one co-simulation slave with this
    /// FMU's description and resources.
    pub fn instantiate_library(
        &self,
        instance_name: &str,
        logging_on: bool,
        so: &Path,
    ) -> Result<Slave> {
        let so = so.to_path_buf();
        let bin_err = |m: String| Error::Binary {
            path: so.display().to_string(),
            message: m,
        };
        // SAFETY: loading a shared library runs its initialisers; an FMU binary is trusted code
        let lib = unsafe { Library::new(&so) }.map_err(|e| bin_err(e.to_string()))?;
        let f = Functions::load(&lib, &so)?;
        let sink: LogSink = Arc::new(Mutex::new(Vec::new()));
        let callbacks = Box::new(CallbackFunctions {
            logger: Some(logger_cb),
            allocate_memory: Some(calloc_cb),
            free_memory: Some(free_cb),
            step_finished: None,
            component_environment: Arc::as_ptr(&sink) as *mut c_void,
        });
        let name = CString::new(instance_name)
            .map_err(|_| Error::Variable("instance name contains NUL".into()))?;
        let guid = CString::new(self.description.guid.clone())
            .map_err(|_| Error::Description("GUID contains NUL".into()))?;
        let resources =
            CString::new(file_uri(&self.dir.path().join("resources"), true)).map_err(|_| {
                Error::Archive {
                    path: self.dir.path().display().to_string(),
                    message: "path contains NUL".into(),
                }
            })?;
        // SAFETY: all pointers are valid C strings / a callback struct that outlives the slave
        let c = unsafe {
            (f.instantiate)(
                name.as_ptr(),
                1,
                guid.as_ptr(),
                resources.as_ptr(),
                &*callbacks,
                0,
                logging_on as c_int,
            )
        };
        if c.is_null() {
            return Err(Error::Call {
                call: "fmi2Instantiate",
                status: "NULL",
                log: std::mem::take(&mut *sink.lock().unwrap_or_else(|e| e.into_inner())),
            });
        }
        let vrs = self
            .description
            .variables
            .iter()
            .map(|v| (v.name.clone(), (v.vr, v.kind)))
            .collect();
        Ok(Slave {
            c,
            f,
            _callbacks: callbacks,
            sink,
            vrs,
            _lib: lib,
        })
    }
}

/// One instantiated co-simulation slave. Dropping it frees the instance.
pub struct Slave {
    c: Comp,
    f: Functions,
    _callbacks: Box<CallbackFunctions>,
    sink: LogSink,
    vrs: HashMap<String, (u32, VarType)>,
    // keep the library loaded while the instance lives (dropped last)
    _lib: Library,
}

const STATUS: [&str; 6] = [
    "fmi2OK",
    "fmi2Warning",
    "fmi2Discard",
    "fmi2Error",
    "fmi2Fatal",
    "fmi2Pending",
];

impl Slave {
    fn check(&self, call: &'static str, status: c_int) -> Result<()> {
        let log = std::mem::take(&mut *self.sink.lock().unwrap_or_else(|e| e.into_inner()));
        if status <= 1 {
            return Ok(());
        }
        Err(Error::Call {
            call,
            status: STATUS
                .get(status as usize)
                .copied()
                .unwrap_or("unknown status"),
            log,
        })
    }

    /// Messages logged since the last call (warnings of successful calls).
    pub fn take_log(&self) -> Vec<String> {
        std::mem::take(&mut *self.sink.lock().unwrap_or_else(|e| e.into_inner()))
    }

    /// Value reference and type of `name`.
    pub fn lookup(&self, name: &str) -> Result<(u32, VarType)> {
        self.vrs
            .get(name)
            .copied()
            .ok_or_else(|| Error::Variable(format!("the model has no variable named {name:?}")))
    }

    /// `fmi2SetupExperiment` (no tolerance).
    pub fn setup_experiment(&mut self, start: f64, stop: Option<f64>) -> Result<()> {
        let s = unsafe {
            (self.f.setup_experiment)(
                self.c,
                0,
                0.0,
                start,
                stop.is_some() as c_int,
                stop.unwrap_or(0.0),
            )
        };
        self.check("fmi2SetupExperiment", s)
    }

    /// `fmi2EnterInitializationMode`.
    pub fn enter_initialization_mode(&mut self) -> Result<()> {
        let s = unsafe { (self.f.enter_init)(self.c) };
        self.check("fmi2EnterInitializationMode", s)
    }

    /// `fmi2ExitInitializationMode`.
    pub fn exit_initialization_mode(&mut self) -> Result<()> {
        let s = unsafe { (self.f.exit_init)(self.c) };
        self.check("fmi2ExitInitializationMode", s)
    }

    /// `fmi2Terminate`.
    pub fn terminate(&mut self) -> Result<()> {
        let s = unsafe { (self.f.terminate)(self.c) };
        self.check("fmi2Terminate", s)
    }

    /// `fmi2Reset`.
    pub fn reset(&mut self) -> Result<()> {
        let s = unsafe { (self.f.reset)(self.c) };
        self.check("fmi2Reset", s)
    }

    /// `fmi2GetReal`.
    pub fn get_real(&mut self, vrs: &[u32]) -> Result<Vec<f64>> {
        let mut out = vec![0.0; vrs.len()];
        let s = unsafe { (self.f.get_real)(self.c, vrs.as_ptr(), vrs.len(), out.as_mut_ptr()) };
        self.check("fmi2GetReal", s).map(|_| out)
    }

    /// `fmi2SetReal`.
    pub fn set_real(&mut self, vrs: &[u32], values: &[f64]) -> Result<()> {
        let n = vrs.len().min(values.len());
        let s = unsafe { (self.f.set_real)(self.c, vrs.as_ptr(), n, values.as_ptr()) };
        self.check("fmi2SetReal", s)
    }

    /// `fmi2DoStep`.
    pub fn do_step(&mut self, t: f64, h: f64) -> Result<()> {
        let s = unsafe { (self.f.do_step)(self.c, t, h, 1) };
        self.check("fmi2DoStep", s)
    }

    /// Set a variable by name from text: a number, `true`/`false`, or any text for a String.
    pub fn set_by_name(&mut self, name: &str, value: &str) -> Result<()> {
        let (vr, kind) = self.lookup(name)?;
        let bad = |what: &str| Error::Variable(format!("{name} = {value:?}: expected {what}"));
        let s = match kind {
            VarType::Real => {
                let v: f64 = value.trim().parse().map_err(|_| bad("a number"))?;
                unsafe { (self.f.set_real)(self.c, &vr, 1, &v) }
            }
            VarType::Integer => {
                let v: c_int = value.trim().parse().map_err(|_| bad("an integer"))?;
                unsafe { (self.f.set_integer)(self.c, &vr, 1, &v) }
            }
            VarType::Boolean => {
                let v: c_int = match value.trim() {
                    "true" | "1" => 1,
                    "false" | "0" => 0,
                    _ => return Err(bad("true or false")),
                };
                unsafe { (self.f.set_boolean)(self.c, &vr, 1, &v) }
            }
            VarType::String => {
                let c = CString::new(value).map_err(|_| bad("text without NUL"))?;
                let p = c.as_ptr();
                unsafe { (self.f.set_string)(self.c, &vr, 1, &p) }
            }
        };
        self.check("fmi2Set*", s)
    }

    /// Read a variable of any numeric type by name as f64 (Booleans as 0/1).
    pub fn get_by_name(&mut self, name: &str) -> Result<f64> {
        let (vr, kind) = self.lookup(name)?;
        match kind {
            VarType::Real => Ok(self.get_real(&[vr])?[0]),
            VarType::Integer => {
                let mut v: c_int = 0;
                let s = unsafe { (self.f.get_integer)(self.c, &vr, 1, &mut v) };
                self.check("fmi2GetInteger", s).map(|_| v as f64)
            }
            VarType::Boolean => {
                let mut v: c_int = 0;
                let s = unsafe { (self.f.get_boolean)(self.c, &vr, 1, &mut v) };
                self.check("fmi2GetBoolean", s).map(|_| v as f64)
            }
            VarType::String => Err(Error::Variable(format!("{name} is a String"))),
        }
    }
}

impl Drop for Slave {
    fn drop(&mut self) {
        // SAFETY: the instance was created by this library and is freed once
        unsafe { (self.f.free_instance)(self.c) };
    }
}

/// One co-simulation run: settings and the recorded outputs.
#[derive(Debug, Clone)]
pub struct Run {
    /// Names of the recorded variables (the model's outputs).
    pub names: Vec<String>,
    /// Rows: time, then one value per name.
    pub rows: Vec<Vec<f64>>,
    /// Messages the FMU logged (warnings of successful calls).
    pub log: Vec<String>,
}

/// Run `fmu` from 0 to `stop_time` with communication step `step`, after setting `settings`
/// (name, value text) before initialisation; records every output after each step.
pub fn simulate(
    fmu: &Fmu,
    stop_time: f64,
    step: f64,
    settings: &[(String, String)],
) -> Result<Run> {
    simulate_with(fmu, None, stop_time, step, settings)
}

/// [`simulate`] with the binary at `library` (when given) in place of the FMU's own for this
/// platform.
pub fn simulate_with(
    fmu: &Fmu,
    library: Option<&Path>,
    stop_time: f64,
    step: f64,
    settings: &[(String, String)],
) -> Result<Run> {
    if !(step.is_finite() && step > 0.0 && stop_time.is_finite() && stop_time > 0.0) {
        return Err(Error::Variable(format!(
            "stop time {stop_time} and step {step} must be positive and finite"
        )));
    }
    let mut slave = match library {
        Some(path) => fmu.instantiate_library("cosim", false, path)?,
        None => fmu.instantiate("cosim", false)?,
    };
    let outputs: Vec<&Variable> = fmu
        .description
        .variables
        .iter()
        .filter(|v| v.causality == "output")
        .collect();
    let names: Vec<String> = outputs.iter().map(|v| v.name.clone()).collect();
    slave.setup_experiment(0.0, Some(stop_time))?;
    for (n, v) in settings {
        slave.set_by_name(n, v)?;
    }
    slave.enter_initialization_mode()?;
    slave.exit_initialization_mode()?;
    let mut log = slave.take_log();
    let read = |slave: &mut Slave, t: f64| -> Result<Vec<f64>> {
        let mut row = vec![t];
        for n in &names {
            row.push(slave.get_by_name(n)?);
        }
        Ok(row)
    };
    let mut rows = vec![read(&mut slave, 0.0)?];
    let steps = (stop_time / step).round().max(1.0) as usize;
    for k in 0..steps {
        let t = k as f64 * step;
        let h = if k + 1 == steps { stop_time - t } else { step };
        slave.do_step(t, h)?;
        rows.push(read(&mut slave, t + h)?);
    }
    slave.terminate()?;
    log.extend(slave.take_log());
    Ok(Run { names, rows, log })
}

/// The FMI 2.0 `binaries/` folder and the library's file extension on the platform this master
/// was built for (FMI 2.0 section 2.3: `win64`, `linux64`, `darwin64`; 32-bit folders are not
/// handled). `None` where the standard names none (ARM Linux, 32-bit platforms).
pub fn binary_folder() -> Option<(&'static str, &'static str)> {
    match (std::env::consts::OS, std::env::consts::ARCH) {
        ("linux", "x86_64") => Some(("linux64", "so")),
        ("windows", "x86_64") => Some(("win64", "dll")),
        ("macos", _) => Some(("darwin64", "dylib")),
        _ => None,
    }
}

/// A `file:` URI for the folder `path` (FMI 2.0's `fmuResourceLocation`), as RFC 8089 writes
/// it: `file:///home/u/x/` on Unix and `file:///C:/Users/u/x/` on Windows (backslashes turned
/// into slashes), with bytes outside the unreserved set percent-encoded (a space is `%20`).
/// `slash` ends it with `/`.
pub fn file_uri(path: &Path, slash: bool) -> String {
    let text = path.to_string_lossy().replace('\\', "/");
    let mut uri = String::from("file://");
    if !text.starts_with('/') {
        // a drive letter path, C:/…
        uri.push('/');
    }
    for b in text.bytes() {
        if b.is_ascii_alphanumeric() || b"-._~/:".contains(&b) {
            uri.push(b as char);
        } else {
            uri.push_str(&format!("%{b:02X}"));
        }
    }
    if slash && !uri.ends_with('/') {
        uri.push('/');
    }
    uri
}

/// Unpack-directory path of a resource file, for masters that pass files to an FMU.
pub fn resource(fmu: &Fmu, name: &str) -> PathBuf {
    fmu.directory().join("resources").join(name)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn file_uris_follow_rfc_8089_on_unix_and_windows_paths() {
        assert_eq!(
            file_uri(Path::new("/tmp/a b/resources"), true),
            "file:///tmp/a%20b/resources/"
        );
        assert_eq!(
            file_uri(Path::new(r"C:\Users\x y\Temp\fmu-1\resources"), true),
            "file:///C:/Users/x%20y/Temp/fmu-1/resources/"
        );
        assert_eq!(file_uri(Path::new("/r/"), false), "file:///r/");
    }
}
