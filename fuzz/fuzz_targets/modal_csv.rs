#![no_main]
libfuzzer_sys::fuzz_target!(|data: &[u8]| pbi_testing::from_bytes::modal_csv(data));
