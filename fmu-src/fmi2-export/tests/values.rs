//! Values through the C surface: refusals of non-finite and out-of-range values with nothing
//! applied, NULL arrays, strings, outputs between steps, the step's checks and its results.

// Test helpers unwrap too: a panic there is the failure report.
#![allow(clippy::unwrap_used)]

mod common;

use common::*;

#[test]
fn nan_and_infinite_inputs_are_refused_naming_the_variable_and_nothing_is_applied() {
    for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
        let env = Env::new();
        let c = unsafe { into_state(&env, CallState::InitializationMode) };
        let r = [vr("gain"), vr("u")];
        let v = [7.0, bad];
        unsafe {
            assert_eq!(ffi::set_real::<M>(c, r.as_ptr(), 2, v.as_ptr()), ERROR);
            assert!(env.any("\"u\"") || env.any("u = "), "{:?}", env.messages());
            assert!(
                env.messages().iter().any(|m| m.contains("u = ") && m.contains("not finite")),
                "{:?}",
                env.messages()
            );
            // The batch is refused whole: gain keeps its start value.
            assert_eq!(ffi::reset::<M>(c), OK);
            ffi::free_instance::<M>(c);
        }
    }
    let env = Env::new();
    let c = unsafe { into_state(&env, CallState::InitializationMode) };
    let r = [vr("gain"), vr("u")];
    unsafe {
        assert_eq!(ffi::set_real::<M>(c, r.as_ptr(), 2, [7.0, f64::NAN].as_ptr()), ERROR);
        // After the error only reset is left; outputs were not touched by the refused batch.
        assert_eq!(ffi::reset::<M>(c), OK);
        assert_eq!(ffi::enter_initialization_mode::<M>(c), OK);
        assert_eq!(get_real(c, "gain"), 1.0);
        ffi::free_instance::<M>(c);
    }
}

#[test]
fn out_of_range_parameters_and_fixed_parameters_after_init_are_refused() {
    let env = Env::new();
    let c = unsafe { into_state(&env, CallState::InitializationMode) };
    let r = [vr("k")];
    unsafe {
        assert_eq!(ffi::set_real::<M>(c, r.as_ptr(), 1, [11.0].as_ptr()), ERROR);
        assert!(env.any("k = 11 is above its maximum 10"), "{:?}", env.messages());
        ffi::free_instance::<M>(c);
    }
    let env = Env::new();
    let c = unsafe { into_state(&env, CallState::StepComplete) };
    unsafe {
        assert_eq!(ffi::set_real::<M>(c, r.as_ptr(), 1, [3.0].as_ptr()), ERROR);
        assert!(env.any("cannot set \"k\""), "{:?}", env.messages());
        ffi::free_instance::<M>(c);
    }
    // A tunable parameter may change between steps; an output never.
    let env = Env::new();
    let c = unsafe { into_state(&env, CallState::StepComplete) };
    unsafe {
        assert_eq!(ffi::set_real::<M>(c, [vr("gain")].as_ptr(), 1, [3.0].as_ptr()), OK);
        assert_eq!(ffi::set_real::<M>(c, [vr("x")].as_ptr(), 1, [3.0].as_ptr()), ERROR);
        ffi::free_instance::<M>(c);
    }
    // Wrong type and unknown value reference.
    let env = Env::new();
    let c = unsafe { into_state(&env, CallState::StepComplete) };
    unsafe {
        assert_eq!(ffi::set_integer::<M>(c, [vr("u")].as_ptr(), 1, [3].as_ptr()), ERROR);
        assert!(env.any("not Integer"), "{:?}", env.messages());
        ffi::free_instance::<M>(c);
    }
    let env = Env::new();
    let c = unsafe { into_state(&env, CallState::StepComplete) };
    unsafe {
        assert_eq!(ffi::get_real::<M>(c, [9999].as_ptr(), 1, [0.0].as_mut_ptr()), ERROR);
        assert!(env.any("unknown value reference 9999"), "{:?}", env.messages());
        ffi::free_instance::<M>(c);
    }
}

#[test]
fn zero_length_calls_with_null_arrays_are_ok() {
    let env = Env::new();
    let c = unsafe { into_state(&env, CallState::StepComplete) };
    unsafe {
        assert_eq!(ffi::get_real::<M>(c, std::ptr::null(), 0, std::ptr::null_mut()), OK);
        assert_eq!(ffi::set_real::<M>(c, std::ptr::null(), 0, std::ptr::null()), OK);
        assert_eq!(ffi::get_integer::<M>(c, std::ptr::null(), 0, std::ptr::null_mut()), OK);
        assert_eq!(ffi::get_boolean::<M>(c, std::ptr::null(), 0, std::ptr::null_mut()), OK);
        assert_eq!(ffi::get_string::<M>(c, std::ptr::null(), 0, std::ptr::null_mut()), OK);
        // A null array with a non-zero count is an error, not a crash.
        assert_eq!(ffi::get_real::<M>(c, std::ptr::null(), 1, std::ptr::null_mut()), ERROR);
        ffi::free_instance::<M>(c);
    }
}

#[test]
fn do_step_checks_the_communication_point_the_step_size_and_the_stop_time() {
    for (t, h, needle) in [
        (0.5, 0.1, "does not match"),
        (0.0, 0.0, "must be positive"),
        (0.0, -1.0, "must be positive"),
        (0.0, 2.0, "passes the stop time"),
    ] {
        let env = Env::new();
        let c = instantiate(&env);
        unsafe {
            assert_eq!(ffi::setup_experiment::<M>(c, 0, 0.0, 0.0, 1, 1.0), OK);
            assert_eq!(ffi::enter_initialization_mode::<M>(c), OK);
            assert_eq!(ffi::exit_initialization_mode::<M>(c), OK);
            assert_eq!(ffi::do_step::<M>(c, t, h, 1), ERROR, "{needle}");
            assert!(env.any(needle), "{:?}", env.messages());
            ffi::free_instance::<M>(c);
        }
    }
    // Ten steps of 0.1 end exactly on the stop time 1.0.
    let env = Env::new();
    let c = instantiate(&env);
    unsafe {
        assert_eq!(ffi::setup_experiment::<M>(c, 0, 0.0, 0.0, 1, 1.0), OK);
        assert_eq!(ffi::enter_initialization_mode::<M>(c), OK);
        assert_eq!(ffi::exit_initialization_mode::<M>(c), OK);
        let mut t = 0.0;
        for _ in 0..10 {
            assert_eq!(ffi::do_step::<M>(c, t, 0.1, 1), OK);
            t += 0.1;
        }
        let mut last = 0.0;
        assert_eq!(ffi::get_real_status::<M>(c, 2, &mut last), OK);
        assert_eq!(last, 1.0, "the clock is origin + n*h, not a running sum");
        ffi::free_instance::<M>(c);
    }
}

#[test]
fn strings_are_copied_in_and_out() {
    let env = Env::new();
    let c = unsafe { into_state(&env, CallState::InitializationMode) };
    let r = [vr("label")];
    unsafe {
        {
            let s = CString::new("hello").unwrap();
            assert_eq!(ffi::set_string::<M>(c, r.as_ptr(), 1, [s.as_ptr()].as_ptr()), OK);
        } // the caller's string is gone now
        let mut out: [fmi2String; 1] = [std::ptr::null()];
        assert_eq!(ffi::get_string::<M>(c, r.as_ptr(), 1, out.as_mut_ptr()), OK);
        assert_eq!(CStr::from_ptr(out[0]).to_str().unwrap(), "hello");
        ffi::free_instance::<M>(c);
    }
}

#[test]
fn outputs_follow_inputs_in_initialization_mode_and_between_steps() {
    let env = Env::new();
    let c = unsafe { into_state(&env, CallState::InitializationMode) };
    unsafe {
        assert_eq!(get_real(c, "y"), 1.0); // x = 0, u = 1 (its start value)
        assert_eq!(ffi::set_real::<M>(c, [vr("u")].as_ptr(), 1, [4.0].as_ptr()), OK);
        assert_eq!(get_real(c, "y"), 4.0);
        ffi::free_instance::<M>(c);
    }
}

#[test]
fn the_model_ending_the_run_is_reported_through_discard_and_terminated() {
    let env = Env::new();
    let c = unsafe { into_state(&env, CallState::StepFailed) };
    let mut term = 0;
    let mut last = -1.0;
    unsafe {
        assert_eq!(
            ffi::get_boolean_status::<M>(c, fmi2StatusKind::fmi2Terminated as c_int, &mut term),
            OK
        );
        assert_eq!(
            ffi::get_real_status::<M>(
                c,
                fmi2StatusKind::fmi2LastSuccessfulTime as c_int,
                &mut last
            ),
            OK
        );
        assert_eq!(term, 1);
        assert_eq!(last, 0.1);
        assert_eq!(ffi::terminate::<M>(c), OK);
        ffi::free_instance::<M>(c);
    }
}

#[test]
fn no_getter_returns_a_non_finite_value_with_ok_after_the_step_that_made_it() {
    // gain · u overflows: the step's outputs are not finite, and the step fails. Neither
    // fmi2Terminate nor a getter may then pass the NaN on with fmi2OK.
    let env = Env::new();
    let c = instantiate(&env);
    unsafe {
        init(c);
        assert_eq!(set_reals(c, &["gain", "u"], &[1e308, 1e308]), OK);
        assert_eq!(ffi::do_step::<M>(c, 0.0, 0.1, 1), ERROR);
        assert!(env.any("x = NaN is not finite"), "{:?}", env.messages());
        env.clear();
        assert_eq!(ffi::terminate::<M>(c), ERROR, "fmi2Terminate is not allowed after an error");
        let (s, _) = try_get_real(c, "x");
        assert_eq!(s, ERROR);
        assert!(env.any("fmi2GetReal: x = NaN is not finite"), "{:?}", env.messages());
        // A finite value is still read, for debugging.
        assert_eq!(try_get_real(c, "u"), (OK, 1e308));
        // Reset starts over from the start values.
        assert_eq!(ffi::reset::<M>(c), OK);
        init(c);
        assert_eq!(try_get_real(c, "x"), (OK, 0.0));
        ffi::free_instance::<M>(c);
    }
}

#[test]
fn an_on_demand_output_is_computed_only_when_read_once_per_change_and_checked() {
    let calls = || ON_DEMAND_CALLS.with(|c| c.get());
    let env = Env::new();
    let c = instantiate(&env);
    unsafe {
        init(c);
        assert_eq!(ffi::do_step::<M>(c, 0.0, 0.1, 1), OK);
        let before = calls();
        // Reading the others does not compute it.
        let x = get_real(c, "x");
        assert!(x > 0.0);
        assert_eq!(get_real(c, "y"), x + 1.0);
        assert_eq!(calls(), before);
        // Reading it does, once, with the others' state and inputs.
        assert_eq!(get_real(c, "z"), 2.0 * x / (1.0 - 3.0));
        assert_eq!(get_real(c, "z"), 2.0 * x / (1.0 - 3.0));
        assert_eq!(calls(), before + 1);
        // A new input, then a step: each makes it stale, and the next read recomputes it.
        assert_eq!(set_reals(c, &["u"], &[2.0]), OK);
        assert_eq!(get_real(c, "z"), 2.0 * x / (2.0 - 3.0));
        assert_eq!(calls(), before + 2);
        assert_eq!(ffi::do_step::<M>(c, 0.1, 0.1, 1), OK);
        let x2 = get_real(c, "x");
        assert_eq!(calls(), before + 2);
        assert_eq!(get_real(c, "z"), 2.0 * x2 / (2.0 - 3.0));
        assert_eq!(calls(), before + 3);
        // Not finite: refused with fmi2Error naming it, though the step that made it passed.
        assert_eq!(set_reals(c, &["u"], &[3.0]), OK);
        assert_eq!(ffi::do_step::<M>(c, 0.2, 0.1, 1), OK);
        let (s, _) = try_get_real(c, "z");
        assert_eq!(s, ERROR);
        assert!(env.any("fmi2GetReal: z = inf is not finite"), "{:?}", env.messages());
        ffi::free_instance::<M>(c);
    }
}
