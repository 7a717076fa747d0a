#![no_main]
//! libFuzzer entry for [`quatdyn_fuzz::scenario`] (the harness and its invariants live there).

libfuzzer_sys::fuzz_target!(|data: &[u8]| quatdyn_fuzz::scenario(data));
