#![no_main]
libfuzzer_sys::fuzz_target!(|data: &[u8]| pbi_testing::from_bytes::matrix_market(data));
