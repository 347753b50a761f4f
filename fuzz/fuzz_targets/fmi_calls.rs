//! The FMU's C entry points driven by random call sequences: two instances, any function in any
//! state, value references from the table and outside it, values from NaN and ±∞ to 1e±300,
//! tiny and huge steps, null arrays, FMU states saved, restored, freed, serialised and restored
//! from corrupted blobs. Every call must return a status (never panic, abort or touch freed
//! memory; the fuzzer builds with AddressSanitizer), and every status must be one FMI 2.0 knows.
//!
//! What the harness leaves out: calls that break the caller's side of the contract (dangling
//! instance or state pointers, arrays shorter than their count), and legal steps that need more
//! than 2 000 internal steps (slow, not wrong: the tests and the bench run those).
#![no_main]

use std::ffi::{CStr, CString, c_char, c_int, c_void};

use libfuzzer_sys::fuzz_target;
use rotorcrack_fmu::ffi::*;
use rotorcrack_fmu::model_description;
use rotorcrack_fmu::variables::{VARIABLES, vr};

unsafe extern "C" fn logger(
    _env: *mut c_void,
    _name: *const c_char,
    _status: c_int,
    _category: *const c_char,
    _format: *const c_char,
    message: *const c_char,
) {
    // read the whole message, so that a dangling or unterminated one is caught
    if !message.is_null() {
        // SAFETY: the FMU passes a NUL-terminated message
        let _ = unsafe { CStr::from_ptr(message) }.to_bytes().len();
    }
}

#[repr(C)]
struct Callbacks {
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

/// Bytes of the input, read front to back; zeros once they run out.
struct Bytes<'a>(&'a [u8]);

impl Bytes<'_> {
    fn u8(&mut self) -> u8 {
        match self.0.split_first() {
            Some((b, rest)) => {
                self.0 = rest;
                *b
            }
            None => 0,
        }
    }
    fn done(&self) -> bool {
        self.0.is_empty()
    }
    fn u32(&mut self) -> u32 {
        u32::from_le_bytes([self.u8(), self.u8(), self.u8(), self.u8()])
    }
    /// A value reference: mostly the table's, sometimes any.
    fn vr(&mut self) -> u32 {
        let k = self.u8() as usize;
        if k < 3 * VARIABLES.len() {
            VARIABLES[k % VARIABLES.len()].vr
        } else {
            self.u32()
        }
    }
    /// A real: the interesting ones often, any bit pattern sometimes.
    fn real(&mut self) -> f64 {
        const SPECIAL: [f64; 16] = [
            0.0,
            -0.0,
            1.0,
            -1.0,
            0.5,
            0.35,
            1e-3,
            1e-12,
            1e-300,
            1e300,
            -1e300,
            f64::NAN,
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::MIN_POSITIVE,
            300.0,
        ];
        let k = self.u8();
        if (k as usize) < 2 * SPECIAL.len() {
            SPECIAL[k as usize % SPECIAL.len()]
        } else {
            let bits = u64::from(self.u32()) | (u64::from(self.u32()) << 32);
            f64::from_bits(bits)
        }
    }
}

struct Instance {
    c: *mut c_void,
    /// live FMU states of this instance
    states: Vec<*mut c_void>,
    /// the internal step limit last accepted, to keep each execution short
    max_step_s: f64,
}

const STRINGS: [&CStr; 6] = [
    c"",
    c"paper_rotor.toml",
    c"../../../../etc/passwd",
    c"/nonexistent/model.toml",
    c"/dev/null",
    c"no such file.json",
];

fn check(status: c_int) {
    // fmi2OK … fmi2Pending
    assert!((0..=5).contains(&status), "status {status}");
}

fuzz_target!(|data: &[u8]| {
    let mut b = Bytes(data);
    let callbacks = Callbacks {
        logger,
        allocate: std::ptr::null(),
        free: std::ptr::null(),
        step_finished: std::ptr::null(),
        env: std::ptr::null_mut(),
    };
    let guid = CString::new(model_description::guid()).expect("no NUL in the GUID");
    let mut instances: Vec<Instance> = Vec::new();
    let mut blobs: Vec<Vec<u8>> = Vec::new();
    let mut ops = 0;
    while !b.done() && ops < 64 {
        ops += 1;
        let op = b.u8() % 24;
        if op == 0 || instances.is_empty() {
            if instances.len() < 2 {
                // SAFETY: valid strings and callbacks that outlive the instance
                let c = unsafe {
                    fmi2Instantiate(
                        c"fuzz".as_ptr(),
                        (b.u8() % 3) as c_int, // 1 = co-simulation, others refused
                        guid.as_ptr(),
                        std::ptr::null(),
                        &callbacks as *const Callbacks as *const _,
                        0,
                        c_int::from(b.u8() % 2),
                    )
                };
                if !c.is_null() {
                    instances.push(Instance {
                        c,
                        states: Vec::new(),
                        max_step_s: 1e-4,
                    });
                }
            }
            continue;
        }
        let k = b.u8() as usize % instances.len();
        let c = instances[k].c;
        // SAFETY (every call below): a live instance, arrays as long as their counts,
        // live states, valid strings
        unsafe {
            match op {
                1 => check(fmi2SetupExperiment(
                    c,
                    c_int::from(b.u8() % 2),
                    b.real(),
                    b.real(),
                    c_int::from(b.u8() % 2),
                    b.real(),
                )),
                2 => check(fmi2EnterInitializationMode(c)),
                3 => check(fmi2ExitInitializationMode(c)),
                4 => check(fmi2Terminate(c)),
                5 => check(fmi2Reset(c)),
                6 => {
                    let (v, x) = (b.vr(), b.real());
                    let s = fmi2SetReal(c, &v, 1, &x);
                    check(s);
                    if v == vr::MAX_STEP && s == 0 {
                        instances[k].max_step_s = x;
                    }
                }
                7 => {
                    let n = b.u8() as usize % 5;
                    let vrs: Vec<u32> = (0..n).map(|_| b.vr()).collect();
                    let mut out = vec![0.0; n];
                    check(fmi2GetReal(c, vrs.as_ptr(), n, out.as_mut_ptr()));
                }
                8 => {
                    let (v, x) = (b.vr(), c_int::from(b.u8() % 3));
                    check(fmi2SetBoolean(c, &v, 1, &x));
                }
                9 => {
                    let v = b.vr();
                    let mut out: c_int = 0;
                    check(fmi2GetBoolean(c, &v, 1, &mut out));
                }
                10 => {
                    let v = b.vr();
                    let text = STRINGS[b.u8() as usize % STRINGS.len()];
                    let p = text.as_ptr();
                    check(fmi2SetString(c, &v, 1, &p));
                }
                11 => {
                    let v = b.vr();
                    let mut out: *const c_char = std::ptr::null();
                    check(fmi2GetString(c, &v, 1, &mut out));
                    if !out.is_null() {
                        let _ = CStr::from_ptr(out).to_bytes().len();
                    }
                }
                12 | 13 => {
                    let (t, h) = (b.real(), b.real());
                    // legal but long steps are the tests' and the bench's
                    let work = h / instances[k].max_step_s;
                    if !(h.is_finite() && h > 0.0 && work > 2000.0 && work <= 1e9) {
                        check(fmi2DoStep(c, t, h, c_int::from(b.u8() % 2)));
                    }
                }
                14 => {
                    let mut s: *mut c_void = std::ptr::null_mut();
                    let status = fmi2GetFMUstate(c, &mut s);
                    check(status);
                    if status == 0 && !s.is_null() && !instances[k].states.contains(&s) {
                        instances[k].states.push(s);
                    }
                }
                15 => {
                    // a state of this instance or of the other one (refused by address)
                    let all: Vec<*mut c_void> = instances
                        .iter()
                        .flat_map(|i| i.states.iter().copied())
                        .collect();
                    if !all.is_empty() {
                        let s = all[b.u8() as usize % all.len()];
                        check(fmi2SetFMUstate(c, s));
                    }
                }
                16 => {
                    let states = &mut instances[k].states;
                    if !states.is_empty() {
                        let i = b.u8() as usize % states.len();
                        let mut s = states[i];
                        let status = fmi2FreeFMUstate(c, &mut s);
                        check(status);
                        if status == 0 {
                            states.swap_remove(i);
                        }
                    }
                }
                17 => {
                    let states = &instances[k].states;
                    if !states.is_empty() {
                        let s = states[b.u8() as usize % states.len()];
                        let mut size = 0usize;
                        check(fmi2SerializedFMUstateSize(c, s, &mut size));
                        if size > 0 && size < 1 << 20 {
                            // sometimes a buffer too small
                            let len = if b.u8() % 8 == 0 { size / 2 } else { size };
                            let mut buf = vec![0 as c_char; len];
                            let status = fmi2SerializeFMUstate(c, s, buf.as_mut_ptr(), len);
                            check(status);
                            if status == 0 {
                                blobs.push(buf.iter().map(|&x| x as u8).collect());
                            }
                        }
                    }
                }
                18 => {
                    // a saved blob, perhaps corrupted, or fuzz bytes
                    let mut blob = if blobs.is_empty() || b.u8() % 4 == 0 {
                        (0..b.u8()).map(|_| b.u8()).collect()
                    } else {
                        blobs[b.u8() as usize % blobs.len()].clone()
                    };
                    for _ in 0..b.u8() % 4 {
                        if !blob.is_empty() {
                            let at = b.u32() as usize % blob.len();
                            blob[at] ^= b.u8();
                        }
                    }
                    let mut s: *mut c_void = std::ptr::null_mut();
                    let status = fmi2DeSerializeFMUstate(
                        c,
                        blob.as_ptr() as *const c_char,
                        blob.len(),
                        &mut s,
                    );
                    check(status);
                    if status == 0 && !s.is_null() && !instances[k].states.contains(&s) {
                        instances[k].states.push(s);
                    }
                }
                19 => {
                    let (v, order, x) = (b.vr(), c_int::from(b.u8() % 4), b.real());
                    check(fmi2SetRealInputDerivatives(c, &v, 1, &order, &x));
                }
                20 => {
                    let (v, order) = (b.vr(), 1 as c_int);
                    let mut x = 0.0;
                    check(fmi2GetRealOutputDerivatives(c, &v, 1, &order, &mut x));
                }
                21 => {
                    let mut x = 0.0;
                    check(fmi2GetRealStatus(c, c_int::from(b.u8() % 4), &mut x));
                    let mut t: c_int = 0;
                    check(fmi2GetBooleanStatus(c, c_int::from(b.u8() % 4), &mut t));
                    check(fmi2CancelStep(c));
                }
                22 => {
                    // null arrays with a non-zero count: refused, not dereferenced
                    check(fmi2GetReal(c, std::ptr::null(), 1, std::ptr::null_mut()));
                    check(fmi2SetReal(c, std::ptr::null(), 1, std::ptr::null()));
                }
                _ => {
                    // free the instance (its states with it)
                    let i = instances.swap_remove(k);
                    fmi2FreeInstance(i.c);
                }
            }
        }
    }
    for i in instances {
        // SAFETY: live instances, each freed once
        unsafe {
            for mut s in i.states {
                check(fmi2FreeFMUstate(i.c, &mut s));
            }
            fmi2FreeInstance(i.c);
        }
    }
});
