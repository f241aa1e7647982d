#![no_main]
libfuzzer_sys::fuzz_target!(|data: &[u8]| fuzz_entry::model_description_fmi2(data));
