//! FMU states, threads, logging categories and the GUID through the C surface.

// Test helpers unwrap too: a panic there is the failure report.
#![allow(clippy::unwrap_used)]

mod common;

use common::*;

#[test]
fn fmu_state_round_trip_continues_bit_identically() {
    let env = Env::new();
    let c = unsafe { into_state(&env, CallState::StepComplete) };
    unsafe {
        run_steps(c, 0.0, 7);
        let mut s: fmi2FMUstate = std::ptr::null_mut();
        assert_eq!(ffi::get_fmu_state::<M>(c, &mut s), OK);
        let first = run_steps(c, 0.7, 20);
        assert_eq!(ffi::set_fmu_state::<M>(c, s), OK);
        let again = run_steps(c, 0.7, 20);
        assert_eq!(first, again);

        // Through bytes, into a second instance.
        let mut n = 0usize;
        assert_eq!(ffi::serialized_fmu_state_size::<M>(c, s, &mut n), OK);
        let mut buf = vec![0 as fmi2Byte; n];
        assert_eq!(ffi::serialize_fmu_state::<M>(c, s, buf.as_mut_ptr(), n), OK);
        let env2 = Env::new();
        let c2 = instantiate(&env2);
        let mut s2: fmi2FMUstate = std::ptr::null_mut();
        assert_eq!(ffi::deserialize_fmu_state::<M>(c2, buf.as_ptr(), n, &mut s2), OK);
        assert_eq!(ffi::set_fmu_state::<M>(c2, s2), OK);
        let third = run_steps(c2, 0.7, 20);
        assert_eq!(first, third);
        // Corrupt bytes are refused, not trusted.
        buf[3] ^= 0x7f;
        assert_eq!(ffi::deserialize_fmu_state::<M>(c2, buf.as_ptr(), n, &mut s2), ERROR);
        ffi::free_fmu_state::<M>(c, &mut s);
        assert!(s.is_null());
        ffi::free_instance::<M>(c);
        ffi::free_instance::<M>(c2);
    }
}

#[test]
fn two_instances_on_two_threads_equal_one_alone() {
    fn one_run() -> Vec<f64> {
        let env = Env::new();
        let c = unsafe { into_state(&env, CallState::StepComplete) };
        let r = unsafe { run_steps(c, 0.0, 500) };
        unsafe { ffi::free_instance::<M>(c) };
        r
    }
    let alone = one_run();
    let a = std::thread::spawn(one_run);
    let b = std::thread::spawn(one_run);
    assert_eq!(a.join().unwrap(), alone);
    assert_eq!(b.join().unwrap(), alone);
}

#[test]
fn debug_logging_categories_are_checked() {
    let env = Env::new();
    let c = unsafe { into_state(&env, CallState::Instantiated) };
    let good = CString::new("logEvents").unwrap();
    let bad = CString::new("logNothing").unwrap();
    unsafe {
        assert_eq!(ffi::set_debug_logging::<M>(c, 1, 1, [good.as_ptr()].as_ptr()), OK);
        assert_eq!(ffi::set_debug_logging::<M>(c, 1, 1, [bad.as_ptr()].as_ptr()), ERROR);
        assert!(env.any("unknown log category \"logNothing\""));
        ffi::free_instance::<M>(c);
    }
}

#[test]
fn the_guid_follows_the_variables() {
    let info = M::info();
    let xml = info.model_description();
    assert!(xml.contains(&info.guid));
    let mut b = ModelBuilder::new("LayerTest", "integrator test model", "2026-12-12T00:00:00Z");
    b.real("u").input(1.0).desc("input").add();
    let other = b.finish();
    assert_ne!(other.guid, info.guid);
    let mut b = ModelBuilder::new("LayerTest", "integrator test model", "2026-12-12T00:00:00Z");
    b.real("u").input(1.0).desc("input").add();
    assert_eq!(b.finish().guid, other.guid, "the GUID is a function of the description");
    let _ = (
        vars().u,
        vars().k,
        vars().gain,
        vars().n,
        vars().panic_now,
        vars().stop_now,
        vars().label,
        vars().x,
        vars().y,
    );
}
