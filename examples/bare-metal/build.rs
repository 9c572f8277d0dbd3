//! With the feature `qemu`, link with the memory layout of QEMU's mps2-an386 board (qemu.x).

fn main() {
    println!("cargo:rerun-if-changed=qemu.x");
    if std::env::var_os("CARGO_FEATURE_QEMU").is_some() {
        let dir = std::env::var("CARGO_MANIFEST_DIR").expect("set by cargo");
        println!("cargo:rustc-link-arg=-T{dir}/qemu.x");
    }
}
