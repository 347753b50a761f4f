//! The FMU's FMI 3.0 entry points driven by random call sequences, as `fmi_calls` does for
//! FMI 2.0: two instances, any function in any state (the ones the FMU does not provide too),
//! value references from the table and outside it, values from NaN to 1e±300, tiny and huge
//! steps, null arrays, nValues that disagree with nValueReferences, FMU states saved, restored,
//! freed, serialised and restored from corrupted blobs, and FMI 2.0 functions called on FMI 3.0
//! instances. Every call must return a status FMI 3.0 knows, never panic or abort.
//!
//! Left out, as in `fmi_calls`: calls that break the caller's side of the contract (dangling
//! pointers, arrays shorter than their count) and legal steps of more than 2 000 internal steps.
#![no_main]

use std::ffi::{CStr, CString, c_char, c_int, c_void};

use libfuzzer_sys::fuzz_target;
use rotorcrack_fmu::ffi::*;
use rotorcrack_fmu::model_description;
use rotorcrack_fmu::variables::{VARIABLES, vr};

unsafe extern "C" fn log3(
    _env: *mut c_void,
    _status: c_int,
    category: *const c_char,
    message: *const c_char,
) {
    // read both strings whole, so that a dangling or unterminated one is caught
    for p in [category, message] {
        if !p.is_null() {
            // SAFETY: the FMU passes NUL-terminated strings
            let _ = unsafe { CStr::from_ptr(p) }.to_bytes().len();
        }
    }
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
    fn flag(&mut self) -> bool {
        self.u8() % 2 == 1
    }
    /// A value reference: mostly the table's (and `time`), sometimes any.
    fn vr(&mut self) -> u32 {
        let k = self.u8() as usize;
        if k == 0 {
            vr::TIME
        } else if k < 3 * VARIABLES.len() {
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
            8.0,
            300.0,
        ];
        let k = self.u8();
        if (k as usize) < 2 * SPECIAL.len() {
            SPECIAL[k as usize % SPECIAL.len()]
        } else {
            f64::from_bits(u64::from(self.u32()) | (u64::from(self.u32()) << 32))
        }
    }
}

struct Instance {
    c: *mut c_void,
    states: Vec<*mut c_void>,
    max_step_s: f64,
}

const STRINGS: [&CStr; 4] = [
    c"",
    c"paper_rotor.toml",
    c"../../../../etc/passwd",
    c"/nonexistent/model.toml",
];

fn check(status: c_int) {
    // fmi3OK … fmi3Fatal
    assert!((0..=4).contains(&status), "status {status}");
}

fuzz_target!(|data: &[u8]| {
    let mut b = Bytes(data);
    let token = CString::new(model_description::instantiation_token()).expect("no NUL in the token");
    let wrong = c"{00000000-0000-0000-0000-000000000000}";
    let mut instances: Vec<Instance> = Vec::new();
    let mut blobs: Vec<Vec<u8>> = Vec::new();
    let mut ops = 0;
    while !b.done() && ops < 64 {
        ops += 1;
        let op = b.u8() % 24;
        if op == 0 || instances.is_empty() {
            if instances.len() < 2 {
                let t = if b.u8() % 8 == 0 { wrong.as_ptr() } else { token.as_ptr() };
                let n_required = usize::from(b.u8() % 8 == 0);
                let required = [vr::DISK_V];
                // SAFETY: valid strings, a plain-function logger, `required` holds 1 reference
                let c = unsafe {
                    fmi3InstantiateCoSimulation(
                        c"fuzz3".as_ptr(),
                        t,
                        std::ptr::null(),
                        false,
                        b.flag(),
                        b.u8() % 8 == 0,
                        b.flag(),
                        required.as_ptr(),
                        n_required,
                        std::ptr::null_mut(),
                        Some(log3),
                        std::ptr::null(),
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
        // SAFETY (every call below): a live instance, arrays at least as long as their counts,
        // live states, valid strings
        unsafe {
            match op {
                1 => check(fmi3EnterInitializationMode(
                    c,
                    b.flag(),
                    b.real(),
                    b.real(),
                    b.flag(),
                    b.real(),
                )),
                2 => check(fmi3ExitInitializationMode(c)),
                3 => check(fmi3Terminate(c)),
                4 => check(fmi3Reset(c)),
                5 => {
                    let (v, x) = (b.vr(), b.real());
                    let s = fmi3SetFloat64(c, &v, 1, &x, 1);
                    check(s);
                    if v == vr::MAX_STEP && s == 0 {
                        instances[k].max_step_s = x;
                    }
                }
                6 => {
                    // nValues may disagree with the count (refused; the arrays hold 4)
                    let n = b.u8() as usize % 5;
                    let n_values = if b.u8() % 4 == 0 { b.u8() as usize % 5 } else { n };
                    let vrs: Vec<u32> = (0..4).map(|_| b.vr()).collect();
                    let mut out = vec![0.0; 4];
                    check(fmi3GetFloat64(c, vrs.as_ptr(), n, out.as_mut_ptr(), n_values));
                }
                7 => {
                    let (v, x) = (b.vr(), b.flag());
                    check(fmi3SetBoolean(c, &v, 1, &x, 1));
                    let mut out = false;
                    check(fmi3GetBoolean(c, &v, 1, &mut out, 1));
                }
                8 => {
                    let v = b.vr();
                    let p = STRINGS[b.u8() as usize % STRINGS.len()].as_ptr();
                    check(fmi3SetString(c, &v, 1, &p, 1));
                    let mut out: *const c_char = std::ptr::null();
                    check(fmi3GetString(c, &v, 1, &mut out, 1));
                    if !out.is_null() {
                        let _ = CStr::from_ptr(out).to_bytes().len();
                    }
                }
                9 | 10 => {
                    let (t, h) = (b.real(), b.real());
                    let work = h / instances[k].max_step_s;
                    if !(h.is_finite() && h > 0.0 && work > 2000.0 && work <= 1e9) {
                        let (mut e, mut s, mut r, mut last) = (false, false, false, 0.0);
                        check(fmi3DoStep(c, t, h, b.flag(), &mut e, &mut s, &mut r, &mut last));
                    }
                }
                11 => {
                    let mut s: *mut c_void = std::ptr::null_mut();
                    let status = fmi3GetFMUState(c, &mut s);
                    check(status);
                    if status == 0 && !s.is_null() && !instances[k].states.contains(&s) {
                        instances[k].states.push(s);
                    }
                }
                12 => {
                    let all: Vec<*mut c_void> = instances
                        .iter()
                        .flat_map(|i| i.states.iter().copied())
                        .collect();
                    if !all.is_empty() {
                        check(fmi3SetFMUState(c, all[b.u8() as usize % all.len()]));
                    }
                }
                13 => {
                    let states = &mut instances[k].states;
                    if !states.is_empty() {
                        let i = b.u8() as usize % states.len();
                        let mut s = states[i];
                        let status = fmi3FreeFMUState(c, &mut s);
                        check(status);
                        if status == 0 {
                            states.swap_remove(i);
                        }
                    }
                }
                14 => {
                    let states = &instances[k].states;
                    if !states.is_empty() {
                        let s = states[b.u8() as usize % states.len()];
                        let mut size = 0usize;
                        check(fmi3SerializedFMUStateSize(c, s, &mut size));
                        if size > 0 && size < 1 << 20 {
                            let len = if b.u8() % 8 == 0 { size / 2 } else { size };
                            let mut buf = vec![0u8; len];
                            let status = fmi3SerializeFMUState(c, s, buf.as_mut_ptr(), len);
                            check(status);
                            if status == 0 {
                                blobs.push(buf);
                            }
                        }
                    }
                }
                15 => {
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
                    let status = fmi3DeserializeFMUState(c, blob.as_ptr(), blob.len(), &mut s);
                    check(status);
                    if status == 0 && !s.is_null() && !instances[k].states.contains(&s) {
                        instances[k].states.push(s);
                    }
                }
                16 => {
                    // functions the FMU does not provide, and types it has none of
                    let v = b.vr();
                    let mut n = 0usize;
                    let mut i32s = [0i32; 1];
                    check(fmi3EnterEventMode(c));
                    check(fmi3EnterStepMode(c));
                    check(fmi3EnterConfigurationMode(c));
                    check(fmi3GetNumberOfContinuousStates(c, &mut n));
                    check(fmi3GetInt32(c, &v, 1, i32s.as_mut_ptr(), 1));
                    check(fmi3SetUInt8(c, &v, 1, [1u8].as_ptr(), 1));
                    check(fmi3SetTime(c, b.real()));
                }
                17 => {
                    // null arrays with a non-zero count: refused, not dereferenced
                    check(fmi3GetFloat64(c, std::ptr::null(), 1, std::ptr::null_mut(), 1));
                    check(fmi3SetFloat64(c, std::ptr::null(), 1, std::ptr::null(), 1));
                    let (mut e, mut s, mut r) = (false, false, false);
                    check(fmi3DoStep(
                        c,
                        0.0,
                        1e-3,
                        true,
                        &mut e,
                        &mut s,
                        &mut r,
                        std::ptr::null_mut(),
                    ));
                }
                18 => {
                    // an FMI 2.0 entry point on an FMI 3.0 instance: refused
                    check(fmi2DoStep(c, 0.0, 1e-3, 1));
                    let (v, x) = (b.vr(), b.real());
                    check(fmi2SetReal(c, &v, 1, &x));
                    fmi2FreeInstance(c); // ignored: not an FMI 2.0 instance
                }
                19 => check(fmi3SetDebugLogging(c, b.flag(), 0, std::ptr::null())),
                _ => {
                    let i = instances.swap_remove(k);
                    fmi3FreeInstance(i.c);
                }
            }
        }
    }
    for i in instances {
        // SAFETY: live instances, each freed once
        unsafe {
            for mut s in i.states {
                check(fmi3FreeFMUState(i.c, &mut s));
            }
            fmi3FreeInstance(i.c);
        }
    }
});
