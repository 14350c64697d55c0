//! A short co-simulation of Pendubot.fmu with ADHDPController.fmu, FMU states got, serialized,
//! restored and freed, and `cycles` instantiate/free cycles of every FMU: the workload run under
//! valgrind by the memory test.

use std::ffi::{CString, c_char, c_int, c_void};
use std::ptr::null;

use importer_tests::{Fmi2CallbackFunctions, RawFmu};

type C = *mut c_void;

fn main() {
    let cycles: usize = std::env::args().nth(1).and_then(|s| s.parse().ok()).unwrap_or(1000);
    let callbacks = Fmi2CallbackFunctions {
        logger: None,
        allocate_memory: None,
        free_memory: None,
        step_finished: None,
        component_environment: std::ptr::null_mut(),
    };
    let fmus: Vec<RawFmu> = ["Pendubot", "ADHDPController", "CartPole"].iter().map(|n| RawFmu::open(n)).collect();
    unsafe {
        for fmu in &fmus {
            let inst: unsafe extern "C" fn(
                *const c_char,
                c_int,
                *const c_char,
                *const c_char,
                *const Fmi2CallbackFunctions,
                c_int,
                c_int,
            ) -> C = fmu.sym("fmi2Instantiate");
            let free: unsafe extern "C" fn(C) = fmu.sym("fmi2FreeInstance");
            let guid = CString::new(fmu.guid.clone()).unwrap();
            for _ in 0..cycles {
                let c = inst(c"soak".as_ptr(), 1, guid.as_ptr(), null(), &callbacks, 0, 0);
                assert!(!c.is_null());
                free(c);
            }
        }
        // A coupled loop with states along the way.
        let (p, k) = (&fmus[0], &fmus[1]);
        let inst_p: unsafe extern "C" fn(
            *const c_char,
            c_int,
            *const c_char,
            *const c_char,
            *const Fmi2CallbackFunctions,
            c_int,
            c_int,
        ) -> C = p.sym("fmi2Instantiate");
        let inst_k: unsafe extern "C" fn(
            *const c_char,
            c_int,
            *const c_char,
            *const c_char,
            *const Fmi2CallbackFunctions,
            c_int,
            c_int,
        ) -> C = k.sym("fmi2Instantiate");
        let (gp, gk) = (CString::new(p.guid.clone()).unwrap(), CString::new(k.guid.clone()).unwrap());
        let pc = inst_p(c"plant".as_ptr(), 1, gp.as_ptr(), null(), &callbacks, 0, 1);
        let kc = inst_k(c"ctrl".as_ptr(), 1, gk.as_ptr(), null(), &callbacks, 0, 1);
        for (fmu, c) in [(p, pc), (k, kc)] {
            let s: unsafe extern "C" fn(C) -> c_int = fmu.sym("fmi2EnterInitializationMode");
            assert_eq!(s(c), 0);
            let s: unsafe extern "C" fn(C) -> c_int = fmu.sym("fmi2ExitInitializationMode");
            assert_eq!(s(c), 0);
        }
        let get_real: unsafe extern "C" fn(C, *const u32, usize, *mut f64) -> c_int = p.sym("fmi2GetReal");
        let set_real_k: unsafe extern "C" fn(C, *const u32, usize, *const f64) -> c_int = k.sym("fmi2SetReal");
        let get_real_k: unsafe extern "C" fn(C, *const u32, usize, *mut f64) -> c_int = k.sym("fmi2GetReal");
        let set_real_p: unsafe extern "C" fn(C, *const u32, usize, *const f64) -> c_int = p.sym("fmi2SetReal");
        let step_p: unsafe extern "C" fn(C, f64, f64, c_int) -> c_int = p.sym("fmi2DoStep");
        let step_k: unsafe extern "C" fn(C, f64, f64, c_int) -> c_int = k.sym("fmi2DoStep");
        let get_state: unsafe extern "C" fn(C, *mut *mut c_void) -> c_int = k.sym("fmi2GetFMUstate");
        let set_state: unsafe extern "C" fn(C, *mut c_void) -> c_int = k.sym("fmi2SetFMUstate");
        let free_state: unsafe extern "C" fn(C, *mut *mut c_void) -> c_int = k.sym("fmi2FreeFMUstate");
        let size: unsafe extern "C" fn(C, *mut c_void, *mut usize) -> c_int = k.sym("fmi2SerializedFMUstateSize");
        let ser: unsafe extern "C" fn(C, *mut c_void, *mut c_char, usize) -> c_int = k.sym("fmi2SerializeFMUstate");
        let de: unsafe extern "C" fn(C, *const c_char, usize, *mut *mut c_void) -> c_int =
            k.sym("fmi2DeSerializeFMUstate");
        let plant = |n| importer_tests::vr("Pendubot", n);
        let ctrl = |n| importer_tests::vr("ADHDPController", n);
        let x_out = ["q1", "dq1", "q2", "dq2", "r"].map(plant);
        let x_in = ["q1", "dq1", "q2", "dq2", "r"].map(ctrl);
        let (tau, torque) = ([ctrl("tau")], [plant("tau")]);
        let mut t = 0.0;
        let mut kept: *mut c_void = std::ptr::null_mut();
        for step in 0..2000 {
            let mut x = [0.0; 5];
            assert_eq!(get_real(pc, x_out.as_ptr(), 5, x.as_mut_ptr()), 0);
            assert_eq!(set_real_k(kc, x_in.as_ptr(), 5, x.as_ptr()), 0);
            assert!(step_k(kc, t, 0.01, 1) <= 1);
            let mut u = [0.0];
            assert_eq!(get_real_k(kc, tau.as_ptr(), 1, u.as_mut_ptr()), 0);
            assert_eq!(set_real_p(pc, torque.as_ptr(), 1, u.as_ptr()), 0);
            assert_eq!(step_p(pc, t, 0.01, 1), 0);
            t += 0.01;
            if step % 500 == 0 {
                let mut s = std::ptr::null_mut();
                assert_eq!(get_state(kc, &mut s), 0);
                let mut n = 0;
                assert_eq!(size(kc, s, &mut n), 0);
                let mut blob = vec![0u8; n];
                assert_eq!(ser(kc, s, blob.as_mut_ptr() as *mut c_char, n), 0);
                let mut back = std::ptr::null_mut();
                assert_eq!(de(kc, blob.as_ptr() as *const c_char, n, &mut back), 0);
                assert_eq!(free_state(kc, &mut s), 0);
                if kept.is_null() {
                    kept = back; // left for fmi2FreeInstance to free
                } else {
                    assert_eq!(free_state(kc, &mut back), 0);
                }
            }
        }
        assert_eq!(set_state(kc, kept), 0);
        for (fmu, c) in [(p, pc), (k, kc)] {
            let free: unsafe extern "C" fn(C) = fmu.sym("fmi2FreeInstance");
            free(c);
        }
    }
    println!("soak done: {cycles} instantiate/free cycles per FMU, 2000 coupled steps");
}
