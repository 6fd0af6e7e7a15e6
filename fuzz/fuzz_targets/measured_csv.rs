#![no_main]
libfuzzer_sys::fuzz_target!(|data: &[u8]| pbi_study::from_bytes::measured_csv(data));
