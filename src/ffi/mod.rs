//! The C ABI: the only door through which C and C++ hosts (MeshLab, Blender, FreeCAD, the
//! `include/lot.hpp` wrapper) reach the library, and the only module with `unsafe` code.
//!
//! Shape, after rustls-ffi: one `#[repr(u32)]` status enum with stable values
//! ([`lot_status`]); every exported function runs inside one panic boundary
//! ([`panic::boundary`]), so no Rust panic ever unwinds into the host; NULL arguments are
//! checked through one helper; out-parameters are written only on success; the detail of the
//! last failure is kept per thread and copied out on request.
//!
//! Threading rule (stated in `lot.h` too): every function may be called from any thread, and
//! concurrent calls on different inputs are safe; a `lot_mesh` may be read from several threads
//! at once but must not be read while it is being freed.
//!
//! `include/lot.h` is generated from this module by cbindgen (`cbindgen.toml`); the item order
//! below is the order of the header. Regenerate it with `LOT_BLESS=1 cargo test --test
//! header_fresh`.

#![allow(non_camel_case_types)]

// Declared in the order the header presents them (rustfmt keeps the order of separated groups).
mod panic;

mod status;

mod version;

mod params;

mod points;

mod mesh;

mod triangulate;

pub use mesh::*;
pub use params::*;
pub use status::*;
pub use triangulate::*;
pub use version::*;
