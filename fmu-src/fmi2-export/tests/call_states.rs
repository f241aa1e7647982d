//! The call-state table through the C surface: what each function answers in each state, the
//! error and fatal states and how an instance leaves them, instantiation refused.

// Test helpers unwrap too: a panic there is the failure report.
#![allow(clippy::unwrap_used)]

mod common;

use common::*;

#[test]
fn every_function_in_every_state_answers_as_the_table_says() {
    let mut checked = 0;
    for f in Func2::ALL {
        for s in CallState::ALL {
            let env = Env::new();
            let c = unsafe { into_state(&env, s) };
            env.clear();
            let r = unsafe { call(f, c) };
            let illegal = env.any("illegal call sequence");
            if f.allowed_in(s) {
                assert!(
                    !illegal,
                    "{} in {s:?} was refused as illegal: {:?}",
                    f.c_name(),
                    env.messages()
                );
                if !always_unsupported(f) {
                    assert!(
                        r == OK || r == DISCARD,
                        "{} in {s:?} returned {r}: {:?}",
                        f.c_name(),
                        env.messages()
                    );
                } else {
                    assert_eq!(r, ERROR, "{} is unsupported", f.c_name());
                    assert!(env.any("not supported"), "{}: {:?}", f.c_name(), env.messages());
                }
            } else {
                assert_eq!(r, ERROR, "{} in {s:?} should be refused", f.c_name());
                assert!(
                    illegal,
                    "{} in {s:?}: no 'illegal call sequence' log: {:?}",
                    f.c_name(),
                    env.messages()
                );
            }
            if f != Func2::FreeInstance {
                unsafe { ffi::free_instance::<M>(c) };
            }
            checked += 1;
        }
    }
    assert_eq!(checked, 31 * 7);
}

#[test]
fn an_error_leaves_reset_and_free() {
    let env = Env::new();
    let c = unsafe { into_state(&env, CallState::Error) };
    unsafe {
        assert_eq!(ffi::do_step::<M>(c, 0.0, 0.1, 1), ERROR);
        assert_eq!(ffi::reset::<M>(c), OK);
        init(c);
        assert_eq!(ffi::do_step::<M>(c, 0.0, 0.1, 1), OK);
        ffi::free_instance::<M>(c);
    }
}

#[test]
fn wrong_guid_returns_null_with_a_log_line() {
    let env = Env::new();
    let name = CString::new("x").unwrap();
    let bad = CString::new("{00000000-0000-0000-0000-000000000000}").unwrap();
    let c = unsafe {
        ffi::instantiate::<M>(
            name.as_ptr(),
            1,
            bad.as_ptr(),
            std::ptr::null(),
            &*env.callbacks,
            0,
            0,
        )
    };
    assert!(c.is_null());
    assert!(env.any("GUID"), "{:?}", env.messages());
}

#[test]
fn model_exchange_and_empty_names_are_refused() {
    let env = Env::new();
    let name = CString::new("x").unwrap();
    let empty = CString::new("").unwrap();
    unsafe {
        assert!(ffi::instantiate::<M>(
            name.as_ptr(),
            0,
            guid().as_ptr(),
            std::ptr::null(),
            &*env.callbacks,
            0,
            0
        )
        .is_null());
        assert!(ffi::instantiate::<M>(
            empty.as_ptr(),
            1,
            guid().as_ptr(),
            std::ptr::null(),
            &*env.callbacks,
            0,
            0
        )
        .is_null());
    }
}

#[test]
fn the_error_state_allows_what_fmi2_allows_there() {
    // FMI 2.0.4 §4.2.4, the error column of the Co-Simulation table: the getters and
    // fmi2GetFMUstate (for debugging), the other FMU-state functions, debug logging, reset
    // and free; not fmi2Terminate, the setters, fmi2DoStep nor the status functions.
    let allowed = [
        Func2::SetDebugLogging,
        Func2::FreeInstance,
        Func2::Reset,
        Func2::GetReal,
        Func2::GetInteger,
        Func2::GetBoolean,
        Func2::GetString,
        Func2::GetFMUstate,
        Func2::SetFMUstate,
        Func2::FreeFMUstate,
        Func2::SerializedFMUstateSize,
        Func2::SerializeFMUstate,
        Func2::DeSerializeFMUstate,
        Func2::GetDirectionalDerivative,
        Func2::GetRealOutputDerivatives,
    ];
    for f in Func2::ALL {
        assert_eq!(
            f.allowed_in(CallState::Error),
            allowed.contains(&f),
            "{} after an error",
            f.c_name()
        );
    }
    let env = Env::new();
    let c = unsafe { into_state(&env, CallState::Error) };
    env.clear();
    unsafe {
        assert_eq!(ffi::terminate::<M>(c), ERROR);
        assert!(env.any("fmi2Terminate: illegal call sequence"), "{:?}", env.messages());
        // Values for debugging, and a state taken there that restores the error state.
        assert_eq!(try_get_real(c, "u"), (OK, 1.0));
        let mut state: fmi2FMUstate = std::ptr::null_mut();
        assert_eq!(ffi::get_fmu_state::<M>(c, &mut state), OK);
        let mut n = 0usize;
        assert_eq!(ffi::serialized_fmu_state_size::<M>(c, state, &mut n), OK);
        let mut buf = vec![0u8; n];
        assert_eq!(
            ffi::serialize_fmu_state::<M>(c, state, buf.as_mut_ptr() as *mut fmi2Byte, n),
            OK
        );
        let mut back: fmi2FMUstate = std::ptr::null_mut();
        assert_eq!(
            ffi::deserialize_fmu_state::<M>(c, buf.as_ptr() as *const fmi2Byte, n, &mut back),
            OK,
            "{:?}",
            env.messages()
        );
        assert_eq!(ffi::free_fmu_state::<M>(c, &mut back), OK);
        assert_eq!(ffi::free_fmu_state::<M>(c, &mut state), OK);
        assert_eq!(ffi::set_debug_logging::<M>(c, 1, 0, std::ptr::null()), OK);
        assert_eq!(ffi::reset::<M>(c), OK);
        ffi::free_instance::<M>(c);
    }
}

#[test]
fn a_saved_state_rolls_an_error_back() {
    let env = Env::new();
    let c = instantiate(&env);
    unsafe {
        init(c);
        let mut saved: fmi2FMUstate = std::ptr::null_mut();
        assert_eq!(ffi::get_fmu_state::<M>(c, &mut saved), OK);
        assert_eq!(set_reals(c, &["u"], &[f64::NAN]), ERROR);
        assert_eq!(ffi::do_step::<M>(c, 0.0, 0.1, 1), ERROR);
        assert_eq!(ffi::set_fmu_state::<M>(c, saved), OK);
        assert_eq!(ffi::do_step::<M>(c, 0.0, 0.1, 1), OK);
        assert_eq!(ffi::free_fmu_state::<M>(c, &mut saved), OK);
        ffi::free_instance::<M>(c);
    }
}

#[test]
fn an_injected_panic_gives_fatal_and_a_log_message() {
    let env = Env::new();
    let c = unsafe { into_state(&env, CallState::StepComplete) };
    unsafe {
        assert_eq!(set_bool(c, "panicNow", true), OK);
        assert_eq!(ffi::do_step::<M>(c, 0.0, 0.1, 1), FATAL);
        assert!(env.any("injected panic for the test"), "{:?}", env.messages());
        // The log line says where; nothing went to stderr (the FMU's panic hook).
        assert!(
            env.messages()
                .iter()
                .any(|m| m.contains("injected panic for the test at ")
                    && m.contains("common/mod.rs:")),
            "{:?}",
            env.messages()
        );
        // Only free is left.
        assert_eq!(ffi::reset::<M>(c), ERROR);
        ffi::free_instance::<M>(c);
    }
}
