//! `lot::io::parse_ply` on binary bodies behind valid headers: the first byte picks a header
//! (endianness, scalar types, normals, colours, lists, elements before the vertices, lying
//! counts), the second the claimed vertex count, the rest is the body. Plain byte fuzzing rarely
//! gets past the header; this target spends its time in the record decoding.
#![no_main]

use libfuzzer_sys::fuzz_target;

#[path = "common.rs"]
mod common;

const HEADERS: &[&str] = &[
    "format binary_little_endian 1.0\nelement vertex {n}\nproperty float x\nproperty float y\nproperty float z\n",
    "format binary_big_endian 1.0\nelement vertex {n}\nproperty double x\nproperty double y\nproperty double z\nproperty float nx\nproperty float ny\nproperty float nz\nproperty uchar red\nproperty uchar green\nproperty uchar blue\nproperty uchar alpha\n",
    "format binary_little_endian 1.0\nelement face 2\nproperty list uchar int vertex_indices\nelement vertex {n}\nproperty int x\nproperty short y\nproperty char z\n",
    "format binary_little_endian 1.0\nelement vertex {n}\nproperty list int float extra\nproperty float x\nproperty float y\nproperty float z\nproperty ushort red\nproperty ushort green\nproperty ushort blue\n",
    "format binary_big_endian 1.0\nelement vertex {n}\nproperty uint z\nproperty uchar y\nproperty ushort x\nproperty float red\nproperty float green\nproperty float blue\nelement face 3\nproperty list uint uint vertex_indices\n",
    "format binary_little_endian 1.0\nelement empty 1000000000000\nelement vertex {n}\nproperty float x\nproperty float y\nproperty float z\nproperty float normal_x\nproperty float normal_y\nproperty float normal_z\n",
    "format binary_little_endian 1.0\nelement camera 3\nproperty list uchar double k\nproperty float f\nelement vertex {n}\nproperty float64 x\nproperty float64 y\nproperty float64 z\n",
    "format ascii 1.0\nelement vertex {n}\nproperty float x\nproperty float y\nproperty float z\nproperty list uchar int idx\n",
];

fuzz_target!(|data: &[u8]| {
    let [pick, count, limit, body @ ..] = data else {
        return;
    };
    let header = HEADERS[*pick as usize % HEADERS.len()];
    // Mostly honest small counts, sometimes absurd ones.
    let n: u64 = match pick / 32 {
        0..=5 => *count as u64,
        6 => (*count as u64) << 32,
        _ => u64::MAX - *count as u64,
    };
    let mut content =
        format!("ply\n{}end_header\n", header.replace("{n}", &n.to_string())).into_bytes();
    content.extend_from_slice(body);
    let (options, _) = common::options(std::slice::from_ref(limit));
    common::check(lot::io::parse_ply(&content, &options), &options);
});
