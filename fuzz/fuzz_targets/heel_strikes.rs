#![no_main]
libfuzzer_sys::fuzz_target!(|data: &[u8]| pbi_testing::from_bytes::heel_strikes(data));
