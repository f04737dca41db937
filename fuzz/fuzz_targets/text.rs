//! `lot::io::parse_text` on arbitrary bytes: a cloud or an error, never a panic, a hang or an
//! allocation the file cannot back. The first byte selects the `max_points` option.
#![no_main]

use libfuzzer_sys::fuzz_target;

#[path = "common.rs"]
mod common;

fuzz_target!(|data: &[u8]| {
    let (options, content) = common::options(data);
    common::check(lot::io::parse_text(content, &options), &options);
});
